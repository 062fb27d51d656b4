#include "scenes.h"

#include <cmath>

namespace curvify::bench {

const std::vector<std::string> scene_names = {"floor_far", "floors", "room", "floors8"};

Grid grid(Vec3 c, double size, int n) {
  Grid g;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      g.positions.push_back(c +
                            Vec3{(i / double(n) - 0.5) * size, 0, (j / double(n) - 0.5) * size});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const std::uint32_t a = std::uint32_t(i * (n + 1) + j), b = a + std::uint32_t(n + 1);
      g.indices.insert(g.indices.end(), {a, a + 1, b, b, a + 1, b + 1});
    }
  return g;
}

namespace {

// Appends a mesh of one primitive (POSITION, NORMAL, TEXCOORD_0) and a node for it.
void add(Scene& s, const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
         const std::vector<std::uint32_t>& indices, Vec3 at = {}) {
  std::vector<float> p, n, uv;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    p.insert(p.end(), {float(positions[i].x), float(positions[i].y), float(positions[i].z)});
    n.insert(n.end(), {float(normals[i].x), float(normals[i].y), float(normals[i].z)});
    uv.insert(uv.end(), {float(positions[i].x * 0.1), float(positions[i].z * 0.1)});
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, p));
  prim.attributes["NORMAL"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, n));
  prim.attributes["TEXCOORD_0"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC2, uv));
  prim.indices = s.add_accessor(AccessorData::from_indices(indices));
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  s.document.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = int(s.document.meshes.size() - 1);
  if (!(at == Vec3{})) node.translation = {at.x, at.y, at.z};
  s.document.nodes.push_back(node);
  s.document.scenes[0].nodes.push_back(int(s.document.nodes.size() - 1));
}

void add_grid(Scene& s, Vec3 c, double size, int n) {
  const Grid g = grid(c, size, n);
  add(s, g.positions, std::vector<Vec3>(g.positions.size(), Vec3{0, 1, 0}), g.indices);
}

// An axis-aligned box of half extents h with per-face normals (24 vertices).
void add_box(Scene& s, Vec3 at, Vec3 h) {
  std::vector<Vec3> p, n;
  std::vector<std::uint32_t> idx;
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (int sign = -1; sign <= 1; sign += 2) {
      const Vec3 nn = axes[a] * double(sign), u = axes[(a + 1) % 3],
                 v = axes[(a + 2) % 3] * double(sign);
      const double hn = a == 0 ? h.x : a == 1 ? h.y : h.z;
      const double hu = (a + 1) % 3 == 0 ? h.x : (a + 1) % 3 == 1 ? h.y : h.z;
      const double hv = (a + 2) % 3 == 0 ? h.x : (a + 2) % 3 == 1 ? h.y : h.z;
      const std::uint32_t base = std::uint32_t(p.size());
      for (const auto& k : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        p.push_back(nn * hn + u * (k.first * hu) + v * (k.second * hv));
        n.push_back(nn);
      }
      idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  add(s, p, n, idx, at);
}

}  // namespace

Scene make_scene(const std::string& name) {
  Scene s;
  s.document.asset.version = "2.0";
  s.document.asset.generator = "curvify_bench_scenes";
  s.document.scenes.emplace_back();
  s.document.defaultScene = 0;
  if (name == "floor_far") {
    add_grid(s, {30, -1, 0}, 40, 8);
  } else if (name == "floors") {
    add_grid(s, {0, -1, 0}, 10, 2);
    add_grid(s, {30, -1, 0}, 20, 4);
    add_grid(s, {-40, -1, 10}, 20, 4);
    add_grid(s, {0, -1, 50}, 20, 4);
    add_grid(s, {5, -1, -25}, 10, 2);
  } else if (name == "floors8") {
    for (const double d : {20.0, 30.0})
      for (const Vec3 dir : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}})
        add_grid(s, dir * d + Vec3{0, -1, 0}, 20, 8);
  } else if (name == "room") {
    add_grid(s, {0, 0, 0}, 20, 4);
    add_box(s, {10, 2, 0}, {0.1, 2, 10});
    add_box(s, {-10, 2, 0}, {0.1, 2, 10});
    add_box(s, {0, 2, 10}, {10, 2, 0.1});
    add_box(s, {0, 2, -10}, {10, 2, 0.1});
    for (int i = 0; i < 12; ++i) {
      const double a = i * 0.5236, r = 3 + (i % 4) * 1.7;
      add_box(s, {r * std::cos(a), 0.5 + 0.1 * (i % 3), r * std::sin(a)},
              {0.5 + 0.1 * (i % 5), 0.5 + 0.1 * (i % 3), 0.5 + 0.05 * (i % 4)});
    }
  }
  return s;
}

}  // namespace curvify::bench
