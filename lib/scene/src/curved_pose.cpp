// Posing a curved-space scene at a time (curvify/curved_space.h; docs/format.md, sections 3,
// 4.1, 5 and 8.1): animation sampling by glTF 2.0's rules, node local isometries by the object
// rule of their sampled translation and rotation, morph weights, skin matrices.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "curvify/curved_space.h"
#include "curvify/node_tree.h"
#include "pose_sampling.h"

namespace curvify::curved_space {

std::vector<double> sample_values(const Scene& scene, const tinygltf::AnimationSampler& s, double t,
                                  int components, bool rotation) {
  const AccessorData& input = scene.accessor(s.input);
  const AccessorData& output = scene.accessor(s.output);
  const std::size_t keys = input.count;
  const bool cubic = s.interpolation == "CUBICSPLINE";
  const std::size_t stride = cubic ? 3 : 1;  // in-tangent, value, out-tangent
  std::vector<double> out(std::size_t(components), 0.0);
  // Morph weights are SCALAR outputs, `components` (the target count) scalars per key.
  const bool grouped = output.components() == 1 && components > 1;
  if (keys == 0 || output.count < keys * stride * (grouped ? std::size_t(components) : 1))
    return out;
  auto value = [&](std::size_t key, std::size_t part) {
    std::vector<double> v(static_cast<std::size_t>(components));
    const std::size_t e = key * stride + part;
    for (int c = 0; c < components; ++c)
      v[std::size_t(c)] =
          grouped ? output.get(e * std::size_t(components) + std::size_t(c), 0) : output.get(e, c);
    return v;
  };
  const std::size_t mid = cubic ? 1 : 0;
  if (t <= input.get(0, 0)) return value(0, mid);
  if (t >= input.get(keys - 1, 0)) return value(keys - 1, mid);
  std::size_t k = 0;
  while (k + 1 < keys && input.get(k + 1, 0) <= t) ++k;
  const double t0 = input.get(k, 0), t1 = input.get(k + 1, 0);
  const double dt = t1 - t0;
  const double u = dt > 0 ? (t - t0) / dt : 0;
  if (s.interpolation == "STEP") return value(k, 0);
  const std::vector<double> a = value(k, mid), b = value(k + 1, mid);
  if (cubic) {
    const std::vector<double> out_tangent = value(k, 2), in_tangent = value(k + 1, 0);
    const double u2 = u * u, u3 = u2 * u;
    for (std::size_t c = 0; c < out.size(); ++c)
      out[c] = (2 * u3 - 3 * u2 + 1) * a[c] + (u3 - 2 * u2 + u) * dt * out_tangent[c] +
               (-2 * u3 + 3 * u2) * b[c] + (u3 - u2) * dt * in_tangent[c];
    return out;
  }
  if (rotation) {  // slerp
    double d = 0;
    for (int c = 0; c < 4; ++c) d += a[std::size_t(c)] * b[std::size_t(c)];
    const double sign = d < 0 ? -1 : 1;
    d = std::abs(d);
    double wa = 1 - u, wb = u;
    if (d < 0.9995) {
      const double theta = std::acos(d);
      wa = std::sin((1 - u) * theta) / std::sin(theta);
      wb = std::sin(u * theta) / std::sin(theta);
    }
    for (std::size_t c = 0; c < 4; ++c) out[c] = wa * a[c] + sign * wb * b[c];
    return out;
  }
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = (1 - u) * a[c] + u * b[c];
  return out;
}

namespace {

// The translation column and the rotation of the polar decomposition of a glTF node matrix
// (docs/format.md, section 3: a reader's fallback for a node without the extension).
void fallback_rigid_motion(const std::vector<double>& m, Vec3& t, Quat& r) {
  t = {m[12], m[13], m[14]};
  double q[3][3];  // rows
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) q[i][j] = m[std::size_t(j * 4 + i)];
  for (int iteration = 0; iteration < 30; ++iteration) {  // Q <- (Q + Q^-T) / 2
    const double det = q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
                       q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                       q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
    if (std::abs(det) < 1e-300) return;
    double inv_t[3][3];  // (Q^-1)^T = cofactor matrix / det
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        inv_t[i][j] = (q[i1][j1] * q[i2][j2] - q[i1][j2] * q[i2][j1]) / det;
      }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q[i][j] = 0.5 * (q[i][j] + inv_t[i][j]);
  }
  // Quaternion of a rotation matrix (Shepperd).
  const double trace = q[0][0] + q[1][1] + q[2][2];
  if (trace > 0) {
    const double s = 2 * std::sqrt(1 + trace);
    r = {(q[2][1] - q[1][2]) / s, (q[0][2] - q[2][0]) / s, (q[1][0] - q[0][1]) / s, s / 4};
  } else if (q[0][0] > q[1][1] && q[0][0] > q[2][2]) {
    const double s = 2 * std::sqrt(1 + q[0][0] - q[1][1] - q[2][2]);
    r = {s / 4, (q[0][1] + q[1][0]) / s, (q[0][2] + q[2][0]) / s, (q[2][1] - q[1][2]) / s};
  } else if (q[1][1] > q[2][2]) {
    const double s = 2 * std::sqrt(1 + q[1][1] - q[0][0] - q[2][2]);
    r = {(q[0][1] + q[1][0]) / s, s / 4, (q[1][2] + q[2][1]) / s, (q[0][2] - q[2][0]) / s};
  } else {
    const double s = 2 * std::sqrt(1 + q[2][2] - q[0][0] - q[1][1]);
    r = {(q[0][2] + q[2][0]) / s, (q[1][2] + q[2][1]) / s, s / 4, (q[1][0] - q[0][1]) / s};
  }
}

}  // namespace

std::vector<Mat4> posed_local_matrices(const Scene& scene, const Root& root, double time,
                                       const WarningSink& warn) {
  const tinygltf::Model& doc = scene.document;
  struct NodePose {
    std::optional<Vec3> translation;
    std::optional<Quat> rotation;
  };
  std::map<int, NodePose> animated;
  for (std::size_t ai = 0; ai < doc.animations.size(); ++ai) {
    const tinygltf::Animation& a = doc.animations[ai];
    for (const tinygltf::AnimationChannel& ch : a.channels) {
      if (ch.target_node < 0 || ch.target_node >= int(doc.nodes.size()) || ch.sampler < 0 ||
          ch.sampler >= int(a.samplers.size()))
        continue;
      const tinygltf::AnimationSampler& s = a.samplers[std::size_t(ch.sampler)];
      if (ch.target_path == "translation") {
        const std::vector<double> v = sample_values(scene, s, time, 3, false);
        animated[ch.target_node].translation = Vec3{v[0], v[1], v[2]};
      } else if (ch.target_path == "rotation") {
        const std::vector<double> v = sample_values(scene, s, time, 4, true);
        animated[ch.target_node].rotation = Quat{v[0], v[1], v[2], v[3]};
      } else if (ch.target_path == "scale" && warn) {
        warn("animations[" + std::to_string(ai) + "]: scale channel of node " +
             std::to_string(ch.target_node) + " ignored (scale is not an isometry)");
      }
    }
  }
  std::vector<Mat4> out(doc.nodes.size());
  for (std::size_t index = 0; index < doc.nodes.size(); ++index) {
    const tinygltf::Node& node = doc.nodes[index];
    Vec3 t;
    Quat r;
    if (node.matrix.size() == 16) fallback_rigid_motion(node.matrix, t, r);
    if (node.translation.size() == 3)
      t = {node.translation[0], node.translation[1], node.translation[2]};
    if (node.rotation.size() == 4)
      r = {node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]};
    const auto anim = animated.find(int(index));
    if (anim != animated.end()) {
      if (anim->second.translation) t = *anim->second.translation;
      if (anim->second.rotation) r = *anim->second.rotation;
      out[index] = node_isometry(root.geometry, t, r, root.radius).m;
      continue;
    }
    if (const std::optional<Mat4> m = node_matrix(node)) {
      out[index] = *m;
      continue;
    }
    if (node.extensions.count(std::string(kExtension)) && warn)
      warn("nodes[" + std::to_string(index) + "]: " + std::string(kExtension) +
           ".matrix is not 16 numbers; using its translation and rotation");
    out[index] = node_isometry(root.geometry, t, r, root.radius).m;
  }
  return out;
}

std::vector<Mat4> posed_world_matrices(const Scene& scene, const Root& root, double time,
                                       const WarningSink& warn) {
  return world_transforms(node_tree(scene.document), posed_local_matrices(scene, root, time, warn));
}

std::vector<double> morph_weights(const Scene& scene, int node, double time) {
  const tinygltf::Model& doc = scene.document;
  const tinygltf::Node& n = doc.nodes[std::size_t(node)];
  std::vector<double> w = n.weights;
  if (w.empty() && n.mesh >= 0 && std::size_t(n.mesh) < doc.meshes.size())
    w = doc.meshes[std::size_t(n.mesh)].weights;
  for (const tinygltf::Animation& a : doc.animations)
    for (const tinygltf::AnimationChannel& ch : a.channels) {
      if (ch.target_node != node || ch.target_path != "weights" || ch.sampler < 0 ||
          ch.sampler >= int(a.samplers.size()) || w.empty())
        continue;
      const std::vector<double> v =
          sample_values(scene, a.samplers[std::size_t(ch.sampler)], time, int(w.size()), false);
      for (std::size_t t = 0; t < w.size(); ++t) w[t] = v[t];
    }
  return w;
}

Mat4 skin_matrix(std::span<const Mat4> joint_worlds, std::span<const Mat4> inverse_binds,
                 std::span<const int> joints, std::span<const double> weights) {
  Mat4 s;  // zero
  for (std::size_t k = 0; k < joints.size() && k < weights.size(); ++k) {
    if (weights[k] == 0) continue;
    const std::size_t j = std::size_t(joints[k]);
    if (j >= joint_worlds.size() || j >= inverse_binds.size()) continue;
    const Mat4 m = joint_worlds[j] * inverse_binds[j];
    for (int e = 0; e < 16; ++e) s.m[std::size_t(e)] += weights[k] * m.m[std::size_t(e)];
  }
  return s;
}

}  // namespace curvify::curved_space
