#include "skinned_tube.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "curvify/fallback_pose.h"

namespace curvify::test {

namespace {

int add_keys(Scene& s, int type, const std::vector<float>& values) {
  return s.add_accessor(AccessorData::from_floats(type, values));
}

}  // namespace

SkinnedTube skinned_tube(const SkinnedTubeSpec& spec) {
  SkinnedTube t;
  Scene& s = t.scene;
  const double a = spec.armature_scale;
  t.armature = add_node(s, -1, {0.5, 0, 0}, {}, {a, a, a});
  // The mesh.
  MeshSpec m;
  for (int r = 0; r < spec.rings; ++r) {
    const double y = spec.length * r / (spec.rings - 1);
    for (int k = 0; k < spec.segments; ++k) {
      const double phi = 2 * std::numbers::pi * k / spec.segments;
      m.positions.insert(m.positions.end(), {float(spec.radius * std::cos(phi)), float(y),
                                             float(spec.radius * std::sin(phi))});
      m.normals.insert(m.normals.end(), {float(std::cos(phi)), 0.f, float(std::sin(phi))});
    }
  }
  const auto seg = std::uint32_t(spec.segments);
  for (std::uint32_t r = 0; r + 1 < std::uint32_t(spec.rings); ++r)
    for (std::uint32_t k = 0; k < seg; ++k) {
      const std::uint32_t v0 = r * seg + k, v1 = r * seg + (k + 1) % seg;
      m.indices.insert(m.indices.end(), {v0, v0 + seg, v1, v1, v0 + seg, v1 + seg});
    }
  const int mesh = add_mesh(s, m);
  // Influences: a smooth bump a joint, centred on the segment it drives; the largest
  // spec.influences of them, normalized.
  const int sets = spec.influences > 4 ? 2 : 1;
  const std::size_t count = m.positions.size() / 3;
  const double h = spec.length / spec.joints;
  std::vector<AccessorData> joints(static_cast<std::size_t>(sets));
  std::vector<std::vector<float>> weights(static_cast<std::size_t>(sets));
  for (auto& j : joints) {
    j.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    j.type = TINYGLTF_TYPE_VEC4;
    j.count = count;
  }
  for (std::size_t v = 0; v < count; ++v) {
    const double y = m.positions[v * 3 + 1];
    std::vector<std::pair<double, int>> w;
    for (int k = 0; k < spec.joints; ++k) {
      const double d = (y - (k + 0.5) * h) / (h * (sets == 2 ? 1.2 : 0.6));
      w.push_back({std::exp(-d * d), k});
    }
    std::stable_sort(w.begin(), w.end(), [](auto x, auto y) { return x.first > y.first; });
    w.resize(std::min<std::size_t>(w.size(), std::size_t(4 * sets)));
    w.resize(std::size_t(4 * sets), {0.0, 0});
    double sum = 0;
    for (const auto& e : w) sum += e.first;
    for (int set = 0; set < sets; ++set)
      for (int c = 0; c < 4; ++c) {
        const auto& e = w[std::size_t(set * 4 + c)];
        joints[std::size_t(set)].bytes.push_back(std::uint8_t(e.second));
        weights[std::size_t(set)].push_back(float(e.first / sum));
      }
  }
  auto& prim = s.document.meshes[std::size_t(mesh)].primitives[0];
  for (int set = 0; set < sets; ++set) {
    prim.attributes["JOINTS_" + std::to_string(set)] = s.add_accessor(joints[std::size_t(set)]);
    prim.attributes["WEIGHTS_" + std::to_string(set)] =
        add_keys(s, TINYGLTF_TYPE_VEC4, weights[std::size_t(set)]);
  }
  // The joint chain and its inverse bind matrices T(0, -y_j, 0) (the mesh node and the joints
  // share the Armature's scale, so it cancels).
  tinygltf::Skin skin;
  std::vector<float> ibm;
  for (int k = 0; k < spec.joints; ++k) {
    const int parent = k == 0 ? t.armature : t.joints.back();
    t.joints.push_back(add_node(s, -1, {0, k == 0 ? 0 : h, 0}, {}, {1, 1, 1}, parent));
    const float col[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, float(-k * h), 0, 1};
    ibm.insert(ibm.end(), col, col + 16);
  }
  skin.joints = t.joints;
  skin.skeleton = t.joints[0];
  skin.inverseBindMatrices = add_keys(s, TINYGLTF_TYPE_MAT4, ibm);
  s.document.skins.push_back(skin);
  t.mesh_node = add_node(s, mesh, {}, {}, {1, 1, 1}, t.armature);
  s.document.nodes[std::size_t(t.mesh_node)].skin = 0;
  // The animation: keys at 0, 0.5 and 1 s.
  tinygltf::Animation anim;
  anim.name = "bend";
  const int input = add_keys(s, TINYGLTF_TYPE_SCALAR, {0, 0.5f, 1});
  auto channel = [&](int node, const char* path, const std::vector<float>& keys, int type) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = add_keys(s, type, keys);
    anim.samplers.push_back(sampler);
    tinygltf::AnimationChannel ch;
    ch.sampler = int(anim.samplers.size() - 1);
    ch.target_node = node;
    ch.target_path = path;
    anim.channels.push_back(ch);
  };
  channel(t.joints[0], "translation", {0, 0, 0, 1, 0.5f, 0, 0, 0, 0}, TINYGLTF_TYPE_VEC3);
  const double step = spec.joints > 1 ? spec.bend / (spec.joints - 1) : 0;
  for (int k = 1; k < spec.joints; ++k) {
    std::vector<float> keys;
    for (const double angle : {0.0, step, -step / 2}) {
      const Quat q = axis_angle({0, 0, 1}, angle);
      keys.insert(keys.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
    }
    channel(t.joints[std::size_t(k)], "rotation", keys, TINYGLTF_TYPE_VEC4);
  }
  if (spec.scale_channel)
    channel(t.joints.back(), "scale", {1, 1, 1, 1.5f, 1.5f, 1.5f, 1, 1, 1}, TINYGLTF_TYPE_VEC3);
  s.document.animations.push_back(anim);
  return t;
}

std::vector<Vec3> fallback_skinned_points(const Scene& s, int node, const PoseSample& pose) {
  const tinygltf::Node& n = s.document.nodes[std::size_t(node)];
  const auto& prim = s.document.meshes[std::size_t(n.mesh)].primitives[0];
  const std::vector<Mat4> world = posed_fallback_world_matrices(s, pose);
  const std::vector<Mat4> joints =
      fallback_joint_matrices(s, s.document.skins[std::size_t(n.skin)], world);
  const AccessorData& pos = s.accessor(prim.attributes.at("POSITION"));
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < pos.count; ++i)
    out.push_back(skin_point(joints, vertex_influences(s, prim, i),
                             {pos.get(i, 0), pos.get(i, 1), pos.get(i, 2)}));
  return out;
}

}  // namespace curvify::test
