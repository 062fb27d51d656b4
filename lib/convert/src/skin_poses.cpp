// Skinned poses of a mesh unit (skin_poses.h). With N the skinned node, J_j(t) = W_j(t) IBM_j
// glTF's joint matrix of the source and U the unit's bake, a vertex x of the unit (x = U x_src)
// is drawn by the fallback at N(new)^-1 sum_k w_k J_j(t) U^-1 x in the node's frame, where the
// unit's vertices lie; at the bind pose that is x itself.
#include "skin_poses.h"

#include "placement.h"

namespace curvify::convert_detail {

namespace {

// World matrices of the source at a pose, composed along c.parent (world placement flattens the
// document's tree, but joints and their ancestors keep their parents there).
std::vector<Mat4> source_worlds(const Converter& c, const PoseSample& pose) {
  const std::vector<Mat4> local = posed_fallback_local_matrices(c.scene, pose);
  std::vector<Mat4> world(local.size());
  for (const int i : c.order) {
    if (std::size_t(i) >= local.size()) continue;
    const int p = c.parent[std::size_t(i)];
    world[std::size_t(i)] =
        p >= 0 ? world[std::size_t(p)] * local[std::size_t(i)] : local[std::size_t(i)];
  }
  return world;
}

}  // namespace

SkinPoses::SkinPoses(const Converter& c, const MeshUnit& u) {
  const auto& doc = c.doc;
  std::vector<PoseSample> samples;
  std::vector<std::vector<Mat4>> worlds;
  Affine unbake;
  if (!invert(u.bake, unbake)) return;  // convert_skins warns: no curved skin
  const Mat4 unbake4 = unbake.to_mat4();
  for (const int node : u.nodes) {
    const int s = doc.nodes[std::size_t(node)].skin;
    if (s < 0 || std::size_t(s) >= doc.skins.size()) continue;
    if (samples.empty()) {
      samples = pose_samples(c.scene, kPosesPerAnimation);
      for (const PoseSample& pose : samples) worlds.push_back(source_worlds(c, pose));
    }
    Affine node_inverse;
    invert(c.nodes[std::size_t(node)].new_world, node_inverse);  // rigid
    const Mat4 to_node = node_inverse.to_mat4();
    const tinygltf::Skin& skin = doc.skins[std::size_t(s)];
    for (std::size_t k = 0; k < samples.size(); ++k) {
      Pose pose;
      pose.name = node_name(doc, node) + ", " + pose_name(c.scene, samples[k]);
      pose.joints = fallback_joint_matrices(c.scene, skin, worlds[k]);
      for (Mat4& m : pose.joints) m = to_node * m * unbake4;
      poses_.push_back(std::move(pose));
    }
  }
}

std::vector<Influences> SkinPoses::influences(const Scene& scene, const tinygltf::Primitive& p,
                                              std::span<const std::uint32_t> kept) {
  if (!p.attributes.count("JOINTS_0") || !p.attributes.count("WEIGHTS_0")) return {};
  std::vector<Influences> out(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) out[i] = vertex_influences(scene, p, kept[i]);
  return out;
}

std::vector<Vec3> SkinPoses::posed(std::size_t k, std::span<const Influences> influences,
                                   std::span<const Vec3> base) const {
  std::vector<Vec3> out(base.size());
  for (std::size_t i = 0; i < base.size() && i < influences.size(); ++i)
    out[i] = skin_point(poses_[k].joints, influences[i], base[i]);
  return out;
}

}  // namespace curvify::convert_detail
