// Stage 1: the posed scene. Reads the CURVIFY_curved_space format (docs/format.md): the root
// extension's geometry and radius, each node's local isometry (16 numbers, column-major) and each
// primitive's optional frame F, and composes curved world isometries in double:
// world = parent * local, curved position = C * F * p4. Animated nodes follow the object rule
// T(exp(t / R)) * Rot(r) of their posed translation and rotation.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "curvify/curved_space.h"
#include "curvify/render.h"

namespace curvify {

namespace {

// Linear, step or cubic-spline sampling of one animation sampler at time t (glTF 2.0 rules);
// `components` values per key (3 translation, 4 rotation). Rotations are normalized by the caller.
std::vector<double> sample(const Scene& scene, const tinygltf::AnimationSampler& s, double t,
                           int components) {
  const AccessorData& input = scene.accessor(s.input);
  const AccessorData& output = scene.accessor(s.output);
  const std::size_t keys = input.count;
  const bool cubic = s.interpolation == "CUBICSPLINE";
  const std::size_t stride = cubic ? 3 : 1;  // in-tangent, value, out-tangent
  std::vector<double> out(std::size_t(components), 0.0);
  if (keys == 0 || output.count < keys * stride) return out;
  auto value = [&](std::size_t key, std::size_t part) {
    std::vector<double> v(static_cast<std::size_t>(components));
    for (int c = 0; c < components; ++c) v[std::size_t(c)] = output.get(key * stride + part, c);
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
  if (components == 4) {  // rotation: slerp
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

struct NodePose {
  std::optional<Vec3> translation;
  std::optional<Quat> rotation;
};

}  // namespace

bool is_curved(const Scene& scene) {
  return curved_space::is_curved(scene.document);
}

PosedScene pose_scene(const Scene& scene, double time, const WarningSink& warn) {
  const tinygltf::Model& doc = scene.document;
  const std::string what = scene.source.empty() ? "scene" : scene.source.filename().string();
  auto warning = [&](const std::string& message) {
    if (warn) warn(what + ": " + message);
  };

  const std::optional<curved_space::Root> root = curved_space::read_root(doc, what);
  if (!root)
    throw Error(what + ": not a curved-space file (no " + std::string(curved_space::kExtension) +
                " extension)");
  PosedScene posed;
  posed.geometry = root->geometry;
  posed.radius = root->radius;
  const Geometry g = posed.geometry;

  // Animated translations and rotations at `time`.
  std::map<int, NodePose> animated;
  for (std::size_t ai = 0; ai < doc.animations.size(); ++ai) {
    const tinygltf::Animation& a = doc.animations[ai];
    for (const tinygltf::AnimationChannel& ch : a.channels) {
      if (ch.target_node < 0 || ch.target_node >= int(doc.nodes.size()) || ch.sampler < 0 ||
          ch.sampler >= int(a.samplers.size()))
        continue;
      const tinygltf::AnimationSampler& s = a.samplers[std::size_t(ch.sampler)];
      if (ch.target_path == "translation") {
        const std::vector<double> v = sample(scene, s, time, 3);
        animated[ch.target_node].translation = Vec3{v[0], v[1], v[2]};
      } else if (ch.target_path == "rotation") {
        const std::vector<double> v = sample(scene, s, time, 4);
        animated[ch.target_node].rotation = Quat{v[0], v[1], v[2], v[3]};
      } else if (ch.target_path == "scale") {
        warning("animations[" + std::to_string(ai) + "]: scale channel of node " +
                std::to_string(ch.target_node) + " ignored (scale is not an isometry)");
      }
    }
  }

  // The node's local isometry: posed by the object rule when animated, else the stored matrix,
  // else the object rule of its fallback translation and rotation.
  auto local_isometry = [&](int index) -> Isometry {
    const tinygltf::Node& node = doc.nodes[std::size_t(index)];
    Vec3 t;
    Quat r;
    if (node.matrix.size() == 16) fallback_rigid_motion(node.matrix, t, r);
    if (node.translation.size() == 3)
      t = {node.translation[0], node.translation[1], node.translation[2]};
    if (node.rotation.size() == 4)
      r = {node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]};
    const auto anim = animated.find(index);
    if (anim != animated.end()) {
      if (anim->second.translation) t = *anim->second.translation;
      if (anim->second.rotation) r = *anim->second.rotation;
      return node_isometry(g, t, r, posed.radius);
    }
    if (const std::optional<Mat4> m = curved_space::node_matrix(node)) return Isometry{*m};
    if (node.extensions.count(std::string(curved_space::kExtension)))
      warning("nodes[" + std::to_string(index) + "]: " + std::string(curved_space::kExtension) +
              ".matrix is not 16 numbers; using its translation and rotation");
    return node_isometry(g, t, r, posed.radius);
  };

  int scene_index = doc.defaultScene >= 0 ? doc.defaultScene : 0;
  std::vector<int> roots;
  if (scene_index < int(doc.scenes.size())) {
    roots = doc.scenes[std::size_t(scene_index)].nodes;
  } else {  // no scenes: every node that is nobody's child is a root
    std::vector<bool> is_child(doc.nodes.size(), false);
    for (const tinygltf::Node& n : doc.nodes)
      for (int c : n.children)
        if (c >= 0 && c < int(is_child.size())) is_child[std::size_t(c)] = true;
    for (std::size_t i = 0; i < doc.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }

  struct Item {
    int node;
    Isometry parent;
    int depth;
  };
  std::vector<Item> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, Isometry{}, 0});
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (item.node < 0 || item.node >= int(doc.nodes.size()) || item.depth > 1024) continue;
    const tinygltf::Node& node = doc.nodes[std::size_t(item.node)];
    const Isometry world = item.parent * local_isometry(item.node);

    if (node.mesh >= 0 && node.mesh < int(doc.meshes.size())) {
      const tinygltf::Mesh& mesh = doc.meshes[std::size_t(node.mesh)];
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = mesh.primitives[p];
        if (!prim.attributes.count("_POSITION4D")) {
          warning("meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) +
                  "] has no _POSITION4D; not drawn");
          continue;
        }
        Isometry frame;
        if (const std::optional<Mat4> m = curved_space::primitive_frame(prim)) frame = Isometry{*m};
        posed.draws.push_back({item.node, node.mesh, int(p), world * frame});
      }
    }
    if (node.camera >= 0 && node.camera < int(doc.cameras.size())) {
      const tinygltf::Camera& cam = doc.cameras[std::size_t(node.camera)];
      if (cam.type != "perspective") {
        warning("cameras[" + std::to_string(node.camera) + "] is " + cam.type +
                "; only perspective cameras are used");
      } else {
        SceneCamera c;
        c.camera = node.camera;
        c.name = !cam.name.empty() ? cam.name : node.name;
        c.world_from_camera = world;
        c.yfov = cam.perspective.yfov > 0 ? cam.perspective.yfov : 0.8;
        c.znear = cam.perspective.znear;
        c.zfar = cam.perspective.zfar;
        posed.cameras.push_back(c);
      }
    }
    const auto lights_ext = node.extensions.find("KHR_lights_punctual");
    if (lights_ext != node.extensions.end() && lights_ext->second.Has("light")) {
      const int li = lights_ext->second.Get("light").GetNumberAsInt();
      if (li >= 0 && li < int(doc.lights.size())) {
        const tinygltf::Light& l = doc.lights[std::size_t(li)];
        if (l.type == "point" || l.type == "spot") {
          Light light;
          light.type = l.type == "spot" ? Light::Type::spot : Light::Type::point;
          if (l.color.size() == 3) light.color = {l.color[0], l.color[1], l.color[2]};
          light.intensity = l.intensity;
          light.inner_cone = l.spot.innerConeAngle;
          light.outer_cone = l.spot.outerConeAngle;
          light.range = l.range;
          light.position = world * origin();
          light.direction = normalized(g, world * Tangent4{{0, 0, -1, 0}});
          posed.lights.push_back(light);
        } else {
          warning("lights[" + std::to_string(li) + "] is " + l.type +
                  "; curved space has no directional light (convert it to a point light)");
        }
      }
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
      stack.push_back({*it, world, item.depth + 1});
  }
  return posed;
}

}  // namespace curvify
