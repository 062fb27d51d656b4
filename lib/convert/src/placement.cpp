// Placement (docs/format.md, section 5): object placement bakes node scale (and the shear a
// non-uniformly scaled parent gives a rotated child) into meshes and keeps node translations
// and rotations, which become isometries T(exp(t/R)) Rot(r); world placement bakes world
// transforms into meshes and flattens the hierarchy. Before either, EXT_mesh_gpu_instancing is
// expanded into nodes and the Euclidean transforms are computed. Skins (skins.cpp) and
// animations (animations.cpp) are then adjusted so that the Euclidean fallback looks and moves
// exactly as before wherever that is possible.
//
// Object placement, for node n with local T_n R_n S_n (S_n diagonal for TRS, R_n^T A for a
// matrix node) and parent bake B_p: the bake is B_n = R_n^T B_p R_n S_n, the new translation
// t'_n = B_p t_n, the rotation is kept. Then W'_n B_n = W_n for the new rigid world W'_n.
#include "placement.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "curvify/node_tree.h"

namespace curvify::convert_detail {

namespace {

const char* kInstancing = "EXT_mesh_gpu_instancing";

Vec3 vec3_of(const std::vector<double>& v, Vec3 fallback) {
  return v.size() == 3 ? Vec3{v[0], v[1], v[2]} : fallback;
}

Quat quat_of(const std::vector<double>& v) {
  if (v.size() != 4) return {};
  Quat q{v[0], v[1], v[2], v[3]};
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!(n > 0)) return {};
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}

bool is_finite(const Affine& a) {
  for (const auto& row : a.a.m)
    for (const double v : row)
      if (!std::isfinite(v)) return false;
  return std::isfinite(a.t.x) && std::isfinite(a.t.y) && std::isfinite(a.t.z);
}

bool has_light(const tinygltf::Node& n) {
  return n.extensions.count("KHR_lights_punctual") > 0;
}

}  // namespace

std::string node_name(const tinygltf::Model& doc, int i) {
  std::string s = "nodes[" + std::to_string(i) + "]";
  if (!doc.nodes[i].name.empty()) s += " '" + doc.nodes[i].name + "'";
  return s;
}

std::array<double, 12> bake_key(const Affine& a) {
  return {a.a.m[0][0], a.a.m[0][1], a.a.m[0][2], a.a.m[1][0], a.a.m[1][1], a.a.m[1][2],
          a.a.m[2][0], a.a.m[2][1], a.a.m[2][2], a.t.x,       a.t.y,       a.t.z};
}

void require_finite(const Converter& c, const std::vector<float>& values, int per_element,
                    const std::string& where) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))
      c.fail(where + " " + std::to_string(k / std::size_t(per_element)) +
             " exceeds float's range once the node transforms are baked in (values too large "
             "to convert)");
}

void expand_instancing(Converter& c) {
  auto& doc = c.doc;
  std::size_t expanded = 0;
  const std::size_t n_nodes = doc.nodes.size();
  for (std::size_t i = 0; i < n_nodes; ++i) {
    const auto it = doc.nodes[i].extensions.find(kInstancing);
    if (it == doc.nodes[i].extensions.end()) continue;
    const std::string where = node_name(doc, int(i)) + ": " + kInstancing;
    const tinygltf::Value& attrs = it->second.Get("attributes");
    if (!attrs.IsObject()) c.fail(where + ": no attributes");
    const AccessorData* parts[3] = {nullptr, nullptr, nullptr};
    const char* names[3] = {"TRANSLATION", "ROTATION", "SCALE"};
    const int components[3] = {3, 4, 3};  // VEC3, VEC4, VEC3 (the extension's spec)
    std::size_t count = 0;
    bool have_count = false;
    for (int k = 0; k < 3; ++k) {
      if (!attrs.Has(names[k])) continue;
      const int acc = attrs.Get(names[k]).GetNumberAsInt();
      parts[k] = &c.scene.accessor(acc);
      c.replaced.insert(acc);
      if (parts[k]->components() != components[k])
        c.fail(where + ": attribute " + names[k] + " (accessors[" + std::to_string(acc) +
               "]) has " + std::to_string(parts[k]->components()) + " components, not " +
               std::to_string(components[k]));
      if (have_count && parts[k]->count != count)
        c.fail(where + ": attribute " + names[k] + " has " + std::to_string(parts[k]->count) +
               " elements, not " + std::to_string(count));
      count = parts[k]->count, have_count = true;
    }
    const int mesh = doc.nodes[i].mesh;
    for (std::size_t k = 0; k < count; ++k) {
      tinygltf::Node child;
      child.name = doc.nodes[i].name + "#" + std::to_string(k);
      child.mesh = mesh;
      if (parts[0])
        child.translation = {parts[0]->get(k, 0), parts[0]->get(k, 1), parts[0]->get(k, 2)};
      if (parts[1])
        child.rotation = {parts[1]->get(k, 0), parts[1]->get(k, 1), parts[1]->get(k, 2),
                          parts[1]->get(k, 3)};
      if (parts[2]) child.scale = {parts[2]->get(k, 0), parts[2]->get(k, 1), parts[2]->get(k, 2)};
      doc.nodes.push_back(std::move(child));
      doc.nodes[i].children.push_back(int(doc.nodes.size() - 1));
    }
    doc.nodes[i].mesh = -1;
    doc.nodes[i].extensions.erase(kInstancing);
    expanded += count;
  }
  if (expanded == 0) return;
  for (auto* list : {&doc.extensionsUsed, &doc.extensionsRequired}) std::erase(*list, kInstancing);
  c.warn(std::string(kInstancing) + ": " + std::to_string(expanded) +
         " instances expanded into nodes (instances are placed as nodes in curved space)");
}

void compute_transforms(Converter& c) {
  const auto& doc = c.doc;
  const std::size_t n = doc.nodes.size();
  const NodeTree tree = node_tree(doc);
  if (!tree.problems.empty()) {
    const NodeTree::Problem& p = tree.problems.front();
    switch (p.kind) {
      case NodeTree::Problem::Kind::child_out_of_range:
        c.fail(node_name(doc, p.node) + ": child " + std::to_string(p.child) + " is out of range");
      case NodeTree::Problem::Kind::own_child:
        c.fail(node_name(doc, p.node) + " is its own child (a cycle)");
      case NodeTree::Problem::Kind::second_parent:
        c.fail(node_name(doc, p.child) + " has two parents (" +
               std::to_string(tree.parent[std::size_t(p.child)]) + " and " +
               std::to_string(p.node) + ")");
    }
  }
  c.parent = tree.parent;
  c.local.assign(n, Affine{});
  c.world.assign(n, Affine{});
  for (std::size_t i = 0; i < n; ++i) {
    const tinygltf::Node& node = doc.nodes[i];
    if (node.matrix.size() == 16) {
      Mat4 m;
      std::copy(node.matrix.begin(), node.matrix.end(), m.m.begin());
      if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
        c.fail(node_name(doc, int(i)) + ": matrix is not affine (last row " +
               std::to_string(m(3, 0)) + " " + std::to_string(m(3, 1)) + " " +
               std::to_string(m(3, 2)) + " " + std::to_string(m(3, 3)) + ")");
      c.local[i] = Affine::from_mat4(m);
    } else {
      const Mat3 r = rotation_matrix(quat_of(node.rotation));
      c.local[i] = {r * Mat3::diagonal(vec3_of(node.scale, {1, 1, 1})),
                    vec3_of(node.translation, {0, 0, 0})};
    }
    for (const auto& row : c.local[i].a.m)
      for (const double v : row)
        if (!std::isfinite(v)) c.fail(node_name(doc, int(i)) + ": transform is not finite");
  }
  c.order = tree.order;
  for (const int i : c.order) {
    c.world[i] = c.parent[i] >= 0 ? c.world[c.parent[i]] * c.local[i] : c.local[i];
    // Finite local transforms can multiply past double's range (400 nested scales of 10).
    if (!is_finite(c.world[i]))
      c.fail(node_name(doc, i) + ": world transform is not finite (the transforms of its " +
             "ancestors multiply beyond double's range)");
  }
  if (c.order.size() != n) c.fail("the node hierarchy has a cycle");
}

namespace {

// Assigns a unit (mesh copy) to node i's mesh for a given bake.
void assign_unit(Converter& c, std::map<std::pair<int, std::array<double, 12>>, int>& units,
                 std::vector<int>& mesh_used, int node, const Affine& bake) {
  auto& doc = c.doc;
  const int mesh = doc.nodes[node].mesh;
  if (mesh < 0) return;
  if (std::size_t(mesh) >= doc.meshes.size())
    c.fail(node_name(doc, node) + ": mesh " + std::to_string(mesh) + " is out of range");
  const auto key = std::make_pair(mesh, bake_key(bake));
  auto it = units.find(key);
  if (it == units.end()) {
    int target = mesh;
    if (mesh_used[mesh]) {
      // The same mesh with another bake: a copy (sharing accessors until they change).
      doc.meshes.push_back(doc.meshes[mesh]);
      target = int(doc.meshes.size() - 1);
      mesh_used.push_back(1);
    }
    mesh_used[mesh] = 1;
    c.units.push_back({target, bake, {}});
    it = units.emplace(key, int(c.units.size() - 1)).first;
  }
  MeshUnit& u = c.units[it->second];
  u.nodes.push_back(node);
  doc.nodes[node].mesh = u.mesh;
}

std::vector<char> scale_animated_nodes(const tinygltf::Model& doc) {
  std::vector<char> r(doc.nodes.size(), 0);
  for (const auto& a : doc.animations)
    for (const auto& ch : a.channels)
      if (ch.target_path == "scale" && ch.target_node >= 0 &&
          std::size_t(ch.target_node) < r.size())
        r[ch.target_node] = 1;
  return r;
}

std::vector<char> joint_nodes(const tinygltf::Model& doc) {
  std::vector<char> r(doc.nodes.size(), 0);
  for (const auto& s : doc.skins)
    for (const int j : s.joints)
      if (j >= 0 && std::size_t(j) < r.size()) r[j] = 1;
  return r;
}

void place_object(Converter& c) {
  auto& doc = c.doc;
  const std::size_t n = doc.nodes.size();
  c.nodes.assign(n, NodePlacement{});
  std::vector<Mat3> bake(n);
  const std::vector<char> scale_animated = scale_animated_nodes(doc);
  std::map<std::pair<int, std::array<double, 12>>, int> units;
  std::vector<int> mesh_used(doc.meshes.size(), 0);
  for (const int i : c.order) {
    const tinygltf::Node& node = doc.nodes[i];
    const int p = c.parent[i];
    const Mat3 parent_bake = p >= 0 ? bake[p] : Mat3{};
    Mat3 rot, shape;
    Quat q;
    Vec3 t = c.local[i].t;
    NodePlacement& out = c.nodes[i];
    if (node.matrix.size() == 16) {
      rot = polar_rotation(c.local[i].a);
      shape = rot.transposed() * c.local[i].a;
      q = quaternion_of(rot);
    } else {
      q = quat_of(node.rotation);
      rot = rotation_matrix(q);
      Vec3 s = vec3_of(node.scale, {1, 1, 1});
      // A zero scale that an animation later grows cannot be baked: keep 1 there.
      if (scale_animated[i]) {
        if (s.x == 0) s.x = 1;
        if (s.y == 0) s.y = 1;
        if (s.z == 0) s.z = 1;
      }
      out.static_scale = s;
      shape = Mat3::diagonal(s);
    }
    // R^T (s I) R = s I: computed as a product it is only nearly so, and a bake that is not
    // exactly the identity would round every vertex of an unscaled mesh through it.
    const double uniform = parent_bake.m[0][0];
    bake[i] = parent_bake == Mat3::diagonal({uniform, uniform, uniform})
                  ? Mat3::diagonal({uniform, uniform, uniform}) * shape
                  : rot.transposed() * parent_bake * rot * shape;
    out.translation = parent_bake * t;
    out.rotation = q;
    out.parent_bake = parent_bake;
    const Affine rigid{rot, out.translation};
    out.new_world = p >= 0 ? c.nodes[p].new_world * rigid : rigid;
    assign_unit(c, units, mesh_used, i, Affine{bake[i], {}});
  }
  // Meshes no node uses are still ported (as if at the origin, unscaled).
  for (std::size_t m = 0; m < mesh_used.size() && m < doc.meshes.size(); ++m)
    if (!mesh_used[m]) c.units.push_back({int(m), Affine{}, {}});
}

namespace {

// World placement's flat hierarchy: every node a root (kept skeleton nodes keep their kept
// children); each scene lists its whole former tree (preorder). `n` is the node count before
// place_world split meshes off nodes (mesh_node[i]: the node that took node i's mesh, or -1);
// keep[i]: node i is a joint or a joint's ancestor.
void flatten_hierarchy(Converter& c, std::size_t n, const std::vector<char>& keep,
                       const std::vector<int>& mesh_node) {
  auto& doc = c.doc;
  // The former tree, read before the children lists are cut (the split-off mesh nodes, from n
  // on, have no children). The reader refused invalid hierarchies, so every walk is complete.
  const NodeTree former = node_tree(doc);
  for (std::size_t i = 0; i < doc.nodes.size(); ++i) {
    auto& ch = doc.nodes[i].children;
    if (i < n && keep[i])
      std::erase_if(ch, [&](int x) { return !(x >= 0 && std::size_t(x) < n && keep[x]); });
    else
      ch.clear();
  }
  for (auto& scene : doc.scenes) {
    std::vector<int> flat;
    for (const NodeTree::Visit& v : former.walk(scene.nodes)) {
      const int i = v.node;
      const bool owned = std::size_t(i) < n && keep[i] && c.parent[i] >= 0;
      if (!owned) flat.push_back(i);
      if (std::size_t(i) < mesh_node.size() && mesh_node[i] >= 0) flat.push_back(mesh_node[i]);
    }
    scene.nodes = flat;
  }
  for (std::size_t i = 0; i < c.parent.size(); ++i)
    if (!(i < n && keep[i])) c.parent[i] = -1;
}

// A kept node's animation channels against its rigid parent: its new local translation is the
// parent's world shape (the rotation-free part of the parent's world matrix, polar
// decomposition) times the source translation, so translation keys map by that shape (as under
// object placement by the parent's bake); its own scale went into the inverse bind matrices, so
// scale keys lose it.
void keep_animation_exact(Converter& c, int i, int p) {
  const Mat3& parent = c.world[p].a;
  Mat3 shape = polar_rotation(parent).transposed() * parent;
  // A uniform shape (the usual case: no scale, or an armature scaled 0.01) exactly so, so that
  // an unscaled skeleton's keys are not rounded through a map that is only nearly the identity.
  const double s = std::cbrt(std::abs(parent.determinant()));
  bool uniform = true;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      uniform &= std::abs(shape.m[r][k] - (r == k ? s : 0.0)) <= 1e-12 * std::max(1.0, s);
  if (uniform) shape = Mat3::diagonal({s, s, s});
  if (std::abs(s - 1) <= 1e-12 && uniform) shape = Mat3{};
  c.nodes[i].parent_bake = shape;
  const tinygltf::Node& node = c.doc.nodes[i];
  if (node.matrix.size() != 16) c.nodes[i].static_scale = vec3_of(node.scale, {1, 1, 1});
}

}  // namespace

void place_world(Converter& c) {
  auto& doc = c.doc;
  const std::size_t n = doc.nodes.size();
  const std::vector<char> joints = joint_nodes(doc);
  c.nodes.assign(n, NodePlacement{});
  std::map<std::pair<int, std::array<double, 12>>, int> units;
  std::vector<int> mesh_used(doc.meshes.size(), 0);
  std::vector<int> mesh_node(n, -1);  // a mesh split off a node that must stay rigid
  // Skeletons stay trees (glTF requires the joints of a skin to have a common root): joints and
  // their ancestors keep their parents, with rigid local transforms. Everything else becomes a
  // root.
  std::vector<char> keep(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (joints[i])
      for (int x = int(i); x >= 0 && !keep[x]; x = c.parent[x]) keep[x] = 1;
  const std::vector<int> order = c.order;
  for (const int i : order) {
    const Affine w = c.world[i];  // a copy: c.world grows below
    c.nodes[i].flattened = !keep[i];
    const Mat3 rot = polar_rotation(w.a);
    const bool has_mesh = doc.nodes[i].mesh >= 0;
    const bool rigid_role = doc.nodes[i].camera >= 0 || has_light(doc.nodes[i]) || joints[i];
    int target = i;
    if (has_mesh && rigid_role) {
      // The node keeps its camera/light/joint role at its rigid world placement; its mesh goes
      // to a new node at the identity.
      tinygltf::Node m;
      m.name = doc.nodes[i].name.empty() ? "mesh" : doc.nodes[i].name + " (mesh)";
      m.mesh = doc.nodes[i].mesh;
      m.skin = doc.nodes[i].skin;
      m.weights = doc.nodes[i].weights;
      doc.nodes[i].mesh = -1;
      doc.nodes[i].skin = -1;
      doc.nodes[i].weights.clear();
      doc.nodes.push_back(std::move(m));
      target = int(doc.nodes.size() - 1);
      mesh_node[i] = target;
      c.nodes.push_back(NodePlacement{});
      c.nodes[target].flattened = true;
      c.parent.push_back(-1);
      c.local.push_back(Affine{});
      c.world.push_back(w);
      c.order.push_back(target);
    }
    NodePlacement& self = c.nodes[i];
    if (has_mesh && !rigid_role) {
      self.translation = {};
      self.rotation = {};
      self.new_world = Affine{};
    } else {
      self.new_world = Affine{rot, w.t};
      Affine local = self.new_world;
      const int p = c.parent[i];
      if (keep[i] && p >= 0) {  // relative to the kept parent (rigid, so invertible)
        Affine parent_inverse;
        invert(c.nodes[p].new_world, parent_inverse);
        local = parent_inverse * self.new_world;
        local.a = polar_rotation(local.a);  // exactly a rotation again
        keep_animation_exact(c, i, p);
      }
      self.translation = local.t;
      self.rotation = quaternion_of(local.a);
    }
    if (has_mesh) {
      c.nodes[target].new_world = Affine{};
      assign_unit(c, units, mesh_used, target, w);
    }
  }
  for (std::size_t m = 0; m < mesh_used.size() && m < doc.meshes.size(); ++m)
    if (!mesh_used[m]) c.units.push_back({int(m), Affine{}, {}});
  flatten_hierarchy(c, n, keep, mesh_node);
  // Remember the split for weights channels (convert_animations).
  for (auto& a : doc.animations)
    for (auto& ch : a.channels)
      if (ch.target_path == "weights" && ch.target_node >= 0 && std::size_t(ch.target_node) < n &&
          mesh_node[ch.target_node] >= 0)
        ch.target_node = mesh_node[ch.target_node];
}

}  // namespace

void place_nodes(Converter& c) {
  if (c.placement == Placement::object)
    place_object(c);
  else
    place_world(c);
}

}  // namespace curvify::convert_detail
