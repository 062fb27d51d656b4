// Cameras, lights and the extension objects (docs/format.md, sections 2, 3, 7 and 8).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "converter.h"
#include "curvify/curved_space.h"

namespace curvify::convert_detail {

void compute_curved_world(Converter& c) {
  c.curved_world.assign(c.doc.nodes.size(), Isometry{});
  for (const int i : c.order) {
    const Isometry m = c.node_matrix(i);
    c.curved_world[i] = c.parent[i] >= 0 ? c.curved_world[c.parent[i]] * m : m;
  }
}

void convert_cameras_and_lights(Converter& c) {
  auto& doc = c.doc;
  for (std::size_t i = 0; i < doc.cameras.size(); ++i)
    if (doc.cameras[i].type == "orthographic")
      c.warn("cameras[" + std::to_string(i) +
             "]: orthographic cameras have no curved-space equivalent; kept for the fallback");

  const char* kLights = "KHR_lights_punctual";
  // The distance a directional light is moved to.
  double distance = c.options.directional_light_distance;
  if (!(distance > 0)) {
    distance = c.farthest > 0 ? 2 * c.farthest : c.radius;
    if (c.g == Geometry::elliptic)
      distance = std::min(distance, 0.9 * std::numbers::pi / 2 * c.radius);
    if (c.g == Geometry::spherical)
      distance = std::min(distance, 0.9 * std::numbers::pi * c.radius);
  }
  std::vector<char> converted(doc.lights.size(), 0);
  const std::size_t n = doc.nodes.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto ext = doc.nodes[i].extensions.find(kLights);
    if (ext == doc.nodes[i].extensions.end() || !ext->second.Has("light")) continue;
    const int light = ext->second.Get("light").GetNumberAsInt();
    if (light < 0 || std::size_t(light) >= doc.lights.size())
      c.fail("nodes[" + std::to_string(i) + "]: light " + std::to_string(light) +
             " is out of range");
    if (doc.lights[light].type != "directional") continue;
    // The light travels along the node's -z: its source lies toward +z, `distance` away from
    // the world origin.
    const Vec3 from = normalize(c.nodes[i].new_world.a * Vec3{0, 0, 1});
    tinygltf::Node point;
    point.name = (doc.lights[light].name.empty() ? std::string("light") : doc.lights[light].name) +
                 " (point)";
    point.extensions[kLights] = ext->second;
    doc.nodes[i].extensions.erase(kLights);
    doc.nodes.push_back(std::move(point));
    const int index = int(doc.nodes.size() - 1);
    NodePlacement np;
    np.translation = from * distance;
    np.new_world = Affine{Mat3{}, np.translation};
    c.nodes.push_back(np);
    c.parent.push_back(-1);
    c.order.push_back(index);
    c.curved_world.push_back(c.node_matrix(index));
    // A root node, in every scene that shows the light's node.
    int root = int(i);
    while (c.parent[root] >= 0) root = c.parent[root];
    for (auto& scene : doc.scenes)
      if (std::find(scene.nodes.begin(), scene.nodes.end(), root) != scene.nodes.end())
        scene.nodes.push_back(index);
    converted[light] = 1;
  }
  for (std::size_t l = 0; l < converted.size(); ++l) {
    if (!converted[l]) continue;
    auto& light = doc.lights[l];
    light.type = "point";
    // Illuminance E (lux) at the origin from a point light of intensity I (candela) at
    // distance d is I / d^2 in the fallback: keep E.
    light.intensity *= distance * distance;
    light.spot = {};
    c.warn("lights[" + std::to_string(l) +
           "]: there is no directional light in curved space: replaced by a point light " +
           std::to_string(distance) + " (source units) from the origin toward the light, " +
           "intensity scaled by the distance squared");
  }
}

void write_node_extensions(Converter& c) {
  for (std::size_t i = 0; i < c.doc.nodes.size(); ++i) {
    tinygltf::Node& node = c.doc.nodes[i];
    const NodePlacement& np = c.nodes[i];
    node.matrix.clear();
    node.scale.clear();
    if (np.translation == Vec3{})
      node.translation.clear();
    else
      node.translation = {np.translation.x, np.translation.y, np.translation.z};
    const Quat& q = np.rotation;
    if (q.x == 0 && q.y == 0 && q.z == 0 && q.w == 1)
      node.rotation.clear();
    else
      node.rotation = {q.x, q.y, q.z, q.w};
    curved_space::set_node_matrix(node, c.node_matrix(int(i)).m);
  }
}

void write_root_extension(Converter& c) {
  curved_space::Root root;
  root.geometry = c.g;
  root.radius = c.radius;
  root.placement = c.placement;
  if (c.tolerance > 0) root.tolerance = c.tolerance;
  // Version 3 only where its additions are used (docs/format.md): otherwise the file means the
  // same under version 2, and readers of version 2 keep reading it.
  root.version = curved_space::kStaticVersion;
  const std::string name(curved_space::kExtension);
  for (const tinygltf::Skin& skin : c.doc.skins)
    if (skin.extensions.count(name)) root.version = curved_space::kVersion;
  for (const tinygltf::Mesh& mesh : c.doc.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives)
      for (const auto& target : p.targets)
        if (target.count(curved_space::kPosition4D) || target.count(curved_space::kNormal4D) ||
            target.count(curved_space::kTangent4D))
          root.version = curved_space::kVersion;
  curved_space::write_root(c.doc, root);
}

}  // namespace curvify::convert_detail
