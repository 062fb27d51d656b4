// Stage 1: the posed scene. Reads the CURVIFY_curved_space format (docs/format.md): the root
// extension's geometry and radius, each node's local isometry (16 numbers, column-major) and each
// primitive's optional frame F, and composes curved world isometries in double:
// world = parent * local, curved position = C * F * p4. Animated nodes follow the object rule
// T(exp(t / R)) * Rot(r) of their posed translation and rotation.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "curvify/curved_space.h"
#include "curvify/node_tree.h"
#include "curvify/render.h"

namespace curvify {

namespace {

// The default scene's draws, cameras and lights at one time, one node at a time (pose_scene
// walks the tree and gives each node its world isometry).
class Poser {
 public:
  Poser(const Scene& scene, const curved_space::Root& root, double time,
        const std::function<void(const std::string&)>& warning, PosedScene& posed)
      : scene_(scene),
        doc_(scene.document),
        root_(root),
        time_(time),
        warning_(warning),
        posed_(posed) {}

  void add_draws(int index, const Isometry& world) {
    const tinygltf::Node& node = doc_.nodes[std::size_t(index)];
    if (node.mesh < 0 || node.mesh >= int(doc_.meshes.size())) return;
    const tinygltf::Mesh& mesh = doc_.meshes[std::size_t(node.mesh)];
    using curved_space::kPosition4D;
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      if (!prim.attributes.count(kPosition4D)) {
        warning_("meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) +
                 "] has no " + std::string(kPosition4D) + "; not drawn");
        continue;
      }
      Isometry frame;
      if (const std::optional<Mat4> m = curved_space::primitive_frame(prim)) frame = Isometry{*m};
      Draw draw{index, node.mesh, int(p), world * frame, {}, {}};
      draw.joints = joint_motions(node, draw.world_from_stored, frame);
      bool morphs = false;
      for (const auto& target : prim.targets) morphs |= target.count(kPosition4D) > 0;
      if (morphs) draw.morph_weights = curved_space::morph_weights(scene_, index, time_);
      posed_.draws.push_back(std::move(draw));
    }
  }

  void add_camera(int index, const Isometry& world) {
    const tinygltf::Node& node = doc_.nodes[std::size_t(index)];
    if (node.camera < 0 || node.camera >= int(doc_.cameras.size())) return;
    const tinygltf::Camera& cam = doc_.cameras[std::size_t(node.camera)];
    if (cam.type != "perspective") {
      warning_("cameras[" + std::to_string(node.camera) + "] is " + cam.type +
               "; only perspective cameras are used");
      return;
    }
    SceneCamera c;
    c.camera = node.camera;
    c.name = !cam.name.empty() ? cam.name : node.name;
    c.world_from_camera = world;
    c.yfov = cam.perspective.yfov > 0 ? cam.perspective.yfov : 0.8;
    c.znear = cam.perspective.znear;
    c.zfar = cam.perspective.zfar;
    posed_.cameras.push_back(c);
  }

  void add_light(int index, const Isometry& world) {
    const tinygltf::Node& node = doc_.nodes[std::size_t(index)];
    const auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext == node.extensions.end() || !ext->second.Has("light")) return;
    const int li = ext->second.Get("light").GetNumberAsInt();
    if (li < 0 || li >= int(doc_.lights.size())) return;
    const tinygltf::Light& l = doc_.lights[std::size_t(li)];
    if (l.type != "point" && l.type != "spot") {
      warning_("lights[" + std::to_string(li) + "] is " + l.type +
               "; curved space has no directional light (convert it to a point light)");
      return;
    }
    Light light;
    light.type = l.type == "spot" ? Light::Type::spot : Light::Type::point;
    if (l.color.size() == 3) light.color = {l.color[0], l.color[1], l.color[2]};
    light.intensity = l.intensity;
    light.inner_cone = l.spot.innerConeAngle;
    light.outer_cone = l.spot.outerConeAngle;
    light.range = l.range;
    light.position = world * origin();
    light.direction = normalized(root_.geometry, world * Tangent4{{0, 0, -1, 0}});
    posed_.lights.push_back(light);
  }

 private:
  // K_j = (C_N F)^-1 C_j(t) B_j F of a skinned node's draw with frame F (stored = C_N F).
  std::vector<Mat4> joint_motions(const tinygltf::Node& node, const Isometry& stored,
                                  const Isometry& frame) {
    std::vector<Mat4> k;
    if (node.skin < 0 || std::size_t(node.skin) >= doc_.skins.size()) return k;
    const tinygltf::Skin& skin = doc_.skins[std::size_t(node.skin)];
    std::optional<std::vector<Mat4>> b;
    try {
      b = curved_space::skin_inverse_bind_matrices(skin,
                                                   "skins[" + std::to_string(node.skin) + "]");
    } catch (const Error& e) {
      warning_(std::string(e.what()) + "; drawn in its stored pose");
    }
    if (!b) return k;
    if (worlds_.empty()) worlds_ = curved_space::posed_world_matrices(scene_, root_, time_);
    const Mat4 stored_inverse = inverse(root_.geometry, stored).m;
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      const int jn = skin.joints[j];
      const Mat4 joint =
          jn >= 0 && std::size_t(jn) < worlds_.size() ? worlds_[std::size_t(jn)] : Mat4::identity();
      k.push_back(stored_inverse * joint * (*b)[j] * frame.m);
    }
    return k;
  }

  const Scene& scene_;
  const tinygltf::Model& doc_;
  const curved_space::Root& root_;
  double time_;
  const std::function<void(const std::string&)>& warning_;
  PosedScene& posed_;
  std::vector<Mat4> worlds_;  // every node's, for skinned draws (their joints), when one needs it
};

}  // namespace

bool is_curved(const Scene& scene) {
  return curved_space::is_curved(scene.document);
}

PosedScene pose_scene(const Scene& scene, double time, const WarningSink& warn) {
  const tinygltf::Model& doc = scene.document;
  const std::string what = scene.source.empty() ? "scene" : scene.source.filename().string();
  const std::function<void(const std::string&)> warning = [&](const std::string& message) {
    if (warn) warn(what + ": " + message);
  };
  const std::optional<curved_space::Root> root = curved_space::read_root(doc, what);
  if (!root)
    throw Error(what + ": not a curved-space file (no " + std::string(curved_space::kExtension) +
                " extension)");
  PosedScene posed;
  posed.geometry = root->geometry;
  posed.radius = root->radius;

  // Local isometries at `time`: animated nodes by the object rule, others their stored matrix.
  const std::vector<Mat4> locals = curved_space::posed_local_matrices(scene, *root, time, warning);
  const NodeTree tree = node_tree(doc);
  const int scene_index = doc.defaultScene >= 0 ? doc.defaultScene : 0;
  // No scenes: every root of the tree.
  const std::vector<int> roots = scene_index < int(doc.scenes.size())
                                     ? doc.scenes[std::size_t(scene_index)].nodes
                                     : tree.roots();
  Poser poser(scene, *root, time, warning, posed);
  std::vector<Isometry> world(doc.nodes.size());
  for (const NodeTree::Visit& v : tree.walk(roots)) {
    const std::size_t n = std::size_t(v.node);
    world[n] = (v.parent >= 0 ? world[std::size_t(v.parent)] : Isometry{}) * Isometry{locals[n]};
    poser.add_draws(v.node, world[n]);
    poser.add_camera(v.node, world[n]);
    poser.add_light(v.node, world[n]);
  }
  return posed;
}

}  // namespace curvify
