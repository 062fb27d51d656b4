// Writes a 1000 x 1000 vertex grid (POSITION, NORMAL, TEXCOORD_0; 1,000,000 vertices,
// 1,996,002 triangles) as a .glb, for the I/O benchmark. Usage: curvify_bench_make_glb OUT.glb
#include <cmath>
#include <iostream>

#include "curvify/io.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: curvify_bench_make_glb OUT.glb\n";
    return 2;
  }
  constexpr int n = 1000;
  std::vector<float> positions, normals, uvs;
  positions.reserve(3 * n * n);
  normals.reserve(3 * n * n);
  uvs.reserve(2 * n * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      // A gently rolling surface, so that normals are not all equal.
      const float u = float(x) / (n - 1), v = float(y) / (n - 1);
      const float h = 0.05f * std::sin(12 * u) * std::cos(9 * v);
      const float dx = 0.05f * 12 * std::cos(12 * u) * std::cos(9 * v),
                  dy = -0.05f * 9 * std::sin(12 * u) * std::sin(9 * v);
      const float len = std::sqrt(dx * dx + dy * dy + 1);
      positions.insert(positions.end(), {u, v, h});
      normals.insert(normals.end(), {-dx / len, -dy / len, 1 / len});
      uvs.insert(uvs.end(), {u, v});
    }
  std::vector<std::uint32_t> indices;
  indices.reserve(6 * (n - 1) * (n - 1));
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const auto i = std::uint32_t(y * n + x);
      indices.insert(indices.end(), {i, i + 1, i + n, i + 1, i + n + 1, i + n});
    }
  curvify::Scene scene;
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] =
      scene.add_accessor(curvify::AccessorData::from_floats(TINYGLTF_TYPE_VEC3, positions));
  p.attributes["NORMAL"] =
      scene.add_accessor(curvify::AccessorData::from_floats(TINYGLTF_TYPE_VEC3, normals));
  p.attributes["TEXCOORD_0"] =
      scene.add_accessor(curvify::AccessorData::from_floats(TINYGLTF_TYPE_VEC2, uvs));
  p.indices = scene.add_accessor(curvify::AccessorData::from_indices(indices));
  tinygltf::Mesh mesh;
  mesh.name = "grid";
  mesh.primitives.push_back(p);
  scene.document.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  scene.document.nodes.push_back(node);
  tinygltf::Scene s;
  s.nodes = {0};
  scene.document.scenes.push_back(s);
  scene.document.defaultScene = 0;
  scene.document.asset.generator = "curvify bench";
  try {
    curvify::write_scene(scene, argv[1]);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  std::cout << n * n << " vertices, " << indices.size() / 3 << " triangles -> " << argv[1] << "\n";
  return 0;
}
