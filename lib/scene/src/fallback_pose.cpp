// The Euclidean fallback posed by glTF 2.0's rules, one animation at a time (fallback_pose.h).
#include "curvify/fallback_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "curvify/node_tree.h"
#include "pose_sampling.h"

namespace curvify {

namespace {

struct Trs {
  std::optional<Vec3> translation, scale;
  std::optional<Quat> rotation;
};

// glTF's T * R * S with the node's own values where `trs` has none.
Mat4 trs_matrix(const tinygltf::Node& node, const Trs& trs) {
  Vec3 t, s{1, 1, 1};
  Quat r;
  if (node.translation.size() == 3)
    t = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.scale.size() == 3) s = {node.scale[0], node.scale[1], node.scale[2]};
  if (node.rotation.size() == 4)
    r = {node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]};
  if (trs.translation) t = *trs.translation;
  if (trs.scale) s = *trs.scale;
  if (trs.rotation) r = *trs.rotation;
  const double n = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
  if (n > 0) r = {r.x / n, r.y / n, r.z / n, r.w / n};
  const Mat4 rot = rotation(r).m;
  Mat4 m = Mat4::identity();
  const double scale[3] = {s.x, s.y, s.z};
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m(row, c) = rot(row, c) * scale[c];
  m(0, 3) = t.x, m(1, 3) = t.y, m(2, 3) = t.z;
  return m;
}

}  // namespace

std::vector<PoseSample> pose_samples(const Scene& scene, std::size_t per_animation) {
  std::vector<PoseSample> out;
  const auto& animations = scene.document.animations;
  for (std::size_t a = 0; a < animations.size(); ++a) {
    std::vector<double> t;
    for (const auto& ch : animations[a].channels) {
      if (ch.sampler < 0 || std::size_t(ch.sampler) >= animations[a].samplers.size()) continue;
      const int input = animations[a].samplers[std::size_t(ch.sampler)].input;
      if (input < 0 || std::size_t(input) >= scene.data.size()) continue;
      const AccessorData& in = scene.accessor(input);
      for (std::size_t k = 0; k < in.count; ++k) t.push_back(in.get(k, 0));
    }
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    const std::size_t n = std::min(t.size(), per_animation);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t pick = n == t.size() || n < 2 ? k : k * (t.size() - 1) / (n - 1);
      out.push_back({int(a), t[pick]});
    }
  }
  return out;
}

std::string pose_name(const Scene& scene, const PoseSample& pose) {
  std::string s = "animations[" + std::to_string(pose.animation) + "]";
  if (pose.animation >= 0 && std::size_t(pose.animation) < scene.document.animations.size() &&
      !scene.document.animations[std::size_t(pose.animation)].name.empty())
    s += " '" + scene.document.animations[std::size_t(pose.animation)].name + "'";
  char time[32];
  std::snprintf(time, sizeof time, "%g", pose.time);
  return s + " at " + time + " s";
}

std::vector<Mat4> posed_fallback_local_matrices(const Scene& scene, const PoseSample& pose) {
  const tinygltf::Model& doc = scene.document;
  std::vector<Trs> animated(doc.nodes.size());
  if (pose.animation >= 0 && std::size_t(pose.animation) < doc.animations.size()) {
    const tinygltf::Animation& a = doc.animations[std::size_t(pose.animation)];
    for (const tinygltf::AnimationChannel& ch : a.channels) {
      if (ch.target_node < 0 || std::size_t(ch.target_node) >= doc.nodes.size() || ch.sampler < 0 ||
          std::size_t(ch.sampler) >= a.samplers.size())
        continue;
      const tinygltf::AnimationSampler& s = a.samplers[std::size_t(ch.sampler)];
      Trs& trs = animated[std::size_t(ch.target_node)];
      if (ch.target_path == "translation" || ch.target_path == "scale") {
        const std::vector<double> v = curved_space::sample_values(scene, s, pose.time, 3, false);
        (ch.target_path == "scale" ? trs.scale : trs.translation) = Vec3{v[0], v[1], v[2]};
      } else if (ch.target_path == "rotation") {
        const std::vector<double> v = curved_space::sample_values(scene, s, pose.time, 4, true);
        trs.rotation = Quat{v[0], v[1], v[2], v[3]};
      }
    }
  }
  std::vector<Mat4> out(doc.nodes.size());
  for (std::size_t i = 0; i < doc.nodes.size(); ++i) {
    const tinygltf::Node& node = doc.nodes[i];
    const Trs& trs = animated[i];
    if (node.matrix.size() == 16 && !trs.translation && !trs.rotation && !trs.scale)
      std::copy(node.matrix.begin(), node.matrix.end(), out[i].m.begin());
    else
      out[i] = trs_matrix(node, trs);
  }
  return out;
}

std::vector<Mat4> posed_fallback_world_matrices(const Scene& scene, const PoseSample& pose) {
  return world_transforms(node_tree(scene.document), posed_fallback_local_matrices(scene, pose));
}

Influences vertex_influences(const Scene& scene, const tinygltf::Primitive& p, std::size_t i) {
  Influences out;
  for (int set = 0;; ++set) {
    const auto j = p.attributes.find("JOINTS_" + std::to_string(set));
    const auto w = p.attributes.find("WEIGHTS_" + std::to_string(set));
    if (j == p.attributes.end() || w == p.attributes.end() || j->second < 0 || w->second < 0) break;
    const AccessorData& jd = scene.accessor(j->second);
    const AccessorData& wd = scene.accessor(w->second);
    if (jd.components() != 4 || wd.components() != 4 || i >= jd.count || i >= wd.count) break;
    for (int c = 0; c < 4; ++c)
      out.joints.push_back(int(jd.get(i, c))), out.weights.push_back(wd.get(i, c));
  }
  return out;
}

std::vector<Mat4> fallback_joint_matrices(const Scene& scene, const tinygltf::Skin& skin,
                                          std::span<const Mat4> world) {
  std::vector<Mat4> out(skin.joints.size());
  const AccessorData* ibm =
      skin.inverseBindMatrices >= 0 && std::size_t(skin.inverseBindMatrices) < scene.data.size()
          ? &scene.accessor(skin.inverseBindMatrices)
          : nullptr;
  for (std::size_t j = 0; j < out.size(); ++j) {
    Mat4 m = Mat4::identity();
    if (ibm && j < ibm->count && ibm->components() == 16)
      for (int k = 0; k < 16; ++k) m.m[std::size_t(k)] = ibm->get(j, k);
    const int jn = skin.joints[j];
    out[j] =
        jn >= 0 && std::size_t(jn) < world.size() ? world[std::size_t(jn)] * m : Mat4::identity();
  }
  return out;
}

Vec3 skin_point(std::span<const Mat4> joint_matrices, const Influences& influences, const Vec3& x) {
  Vec3 sum;
  for (std::size_t k = 0; k < influences.joints.size(); ++k) {
    const double w = influences.weights[k];
    const int j = influences.joints[k];
    if (w == 0 || j < 0 || std::size_t(j) >= joint_matrices.size()) continue;
    const Vec4 p = joint_matrices[std::size_t(j)] * Vec4{x.x, x.y, x.z, 1};
    sum = sum + Vec3{p.x, p.y, p.z} * w;
  }
  return sum;
}

}  // namespace curvify
