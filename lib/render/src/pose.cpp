// Stage 1: the posed scene. Reads the CURVIFY_curved_space format (docs/format.md): the root
// extension's geometry and radius, each node's local isometry (16 numbers, column-major) and each
// primitive's optional frame F, and composes curved world isometries in double:
// world = parent * local, curved position = C * F * p4. Animated nodes follow the object rule
// T(exp(t / R)) * Rot(r) of their posed translation and rotation.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "curvify/curved_space.h"
#include "curvify/render.h"

namespace curvify {

namespace {}  // namespace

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

  // Local isometries at `time`: animated nodes by the object rule, others their stored matrix.
  const std::vector<Mat4> locals = curved_space::posed_local_matrices(scene, *root, time, warning);
  auto local_isometry = [&](int index) { return Isometry{locals[std::size_t(index)]}; };
  std::vector<Mat4> worlds;  // every node's, for skinned draws (their joints)
  // K_j = (C_N F)^-1 C_j(t) B_j F of a skinned node's draw with frame F (stored = C_N F).
  auto joint_motions = [&](const tinygltf::Node& node, const Isometry& stored,
                           const Isometry& frame) {
    std::vector<Mat4> k;
    if (node.skin < 0 || std::size_t(node.skin) >= doc.skins.size()) return k;
    const tinygltf::Skin& skin = doc.skins[std::size_t(node.skin)];
    std::optional<std::vector<Mat4>> b;
    try {
      b = curved_space::skin_inverse_bind_matrices(skin,
                                                   "skins[" + std::to_string(node.skin) + "]");
    } catch (const Error& e) {
      warning(std::string(e.what()) + "; drawn in its stored pose");
    }
    if (!b) return k;
    if (worlds.empty()) worlds = curved_space::posed_world_matrices(scene, *root, time);
    const Mat4 stored_inverse = inverse(g, stored).m;
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      const int jn = skin.joints[j];
      const Mat4 joint =
          jn >= 0 && std::size_t(jn) < worlds.size() ? worlds[std::size_t(jn)] : Mat4::identity();
      k.push_back(stored_inverse * joint * (*b)[j] * frame.m);
    }
    return k;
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
        Draw draw{item.node, node.mesh, int(p), world * frame, {}, {}};
        draw.joints = joint_motions(node, draw.world_from_stored, frame);
        bool morphs = false;
        for (const auto& target : prim.targets) morphs |= target.count("_POSITION4D") > 0;
        if (morphs) draw.morph_weights = curved_space::morph_weights(scene, item.node, time);
        posed.draws.push_back(std::move(draw));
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
