// ConvertOptions::gpu_order (the tool's --no-gpu-order turns it off): triangle primitives come
// out in meshoptimizer's vertex-cache order. The order must be applied (the
// average cache miss ratio of a refined grid drops below a bound that the refinement's own
// order does not meet), change nothing drawn (the same triangles, with the same winding and
// the same values of every attribute and morph target, 4D ones included), keep every vertex,
// and give the same bytes every time and for every thread count.
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "convert_checks.h"
#include "curvify/io.h"

namespace curvify::test {
namespace {

// A 12 x 12 grid 2.5 units from the origin with a morph target, and a box used by two nodes
// of different scale (so the mesh is duplicated; unrefined copies share their indices).
// 192 box triangles: 7 is prime to it.
Scene grid_scene() {
  Scene s = empty_scene();
  MeshSpec g = grid({0, 0, 0}, 2, 12);
  std::vector<float> delta(g.positions.size());
  for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = 0.01f * float(i % 7);
  g.target_positions.push_back(delta);
  add_node(s, add_mesh(s, g), {2.5, -0.5, 0});
  // The box's triangles scattered (triangle t goes to 7 t mod n), so that an order can show.
  MeshSpec b = subdivided_box({0, 0, 0}, {0.4, 0.4, 0.4}, 4);
  const std::size_t n = b.indices.size() / 3;
  std::vector<std::uint32_t> scattered(b.indices.size());
  for (std::size_t t = 0; t < n; ++t)
    for (int j = 0; j < 3; ++j) scattered[3 * (7 * t % n) + j] = b.indices[3 * t + j];
  b.indices = scattered;
  const int box = add_mesh(s, b);
  add_node(s, box, {-1, 0, 0});
  add_node(s, box, {-1, 0, 1}, {}, {2, 2, 2});
  return s;
}

ConvertOptions refined(bool gpu_order) {
  ConvertOptions o;
  o.geometry = Geometry::hyperbolic;
  o.refine = Refine::uniform;
  o.tolerance = 2e-4;
  o.gpu_order = gpu_order;
  return o;
}

Scene converted(const ConvertOptions& o) {
  Scene s = grid_scene();
  convert_scene(s, o);
  return s;
}

std::vector<char> file_bytes(const Scene& s, const std::string& name) {
  const auto file = std::filesystem::path(::testing::TempDir()) / (name + ".glb");
  write_scene(s, file);
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(file);
  return bytes;
}

// Average cache miss ratio of a primitive (FIFO cache of 16 vertices, as docs/benchmarks.md).
double acmr(const Scene& s, const tinygltf::Primitive& p) {
  const std::vector<std::uint32_t> idx = s.data[std::size_t(p.indices)].to_indices();
  const std::size_t vertices = s.data[std::size_t(p.attributes.at("POSITION"))].count;
  return meshopt_analyzeVertexCache(idx.data(), idx.size(), vertices, 16, 0, 0).acmr;
}

// The primitive's triangles as what they draw: each vertex as the bytes of all its attributes
// and morph-target values, each triangle rotated to start at its smallest vertex (winding
// kept), all sorted.
std::vector<std::vector<std::uint8_t>> drawn_triangles(const Scene& s,
                                                       const tinygltf::Primitive& p) {
  std::vector<int> accessors;
  for (const auto& [name, acc] : p.attributes) accessors.push_back(acc);
  for (const auto& t : p.targets)
    for (const auto& [name, acc] : t) accessors.push_back(acc);
  auto vertex = [&](std::uint32_t v) {
    std::vector<std::uint8_t> key;
    for (const int acc : accessors) {
      const AccessorData& d = s.data[std::size_t(acc)];
      const auto* at = d.bytes.data() + v * d.element_size();
      key.insert(key.end(), at, at + d.element_size());
    }
    return key;
  };
  const std::vector<std::uint32_t> idx = s.data[std::size_t(p.indices)].to_indices();
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    std::vector<std::uint8_t> k[3] = {vertex(idx[t]), vertex(idx[t + 1]), vertex(idx[t + 2])};
    const int first = int(std::min_element(k, k + 3) - k);
    std::vector<std::uint8_t> tri;
    for (int j = 0; j < 3; ++j)
      tri.insert(tri.end(), k[(first + j) % 3].begin(), k[(first + j) % 3].end());
    out.push_back(std::move(tri));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(GpuOrder, LowersTheCacheMissRatioOfARefinedGrid) {
  const Scene ordered = converted(refined(true)), unordered = converted(refined(false));
  const tinygltf::Primitive& a = ordered.document.meshes[0].primitives[0];
  const tinygltf::Primitive& b = unordered.document.meshes[0].primitives[0];
  ASSERT_GT(ordered.data[std::size_t(a.indices)].count, 3000u) << "the grid was not refined";
  // 0.75 is the goal of issue 21; a grid's best is about 0.5 (vertices per triangle).
  EXPECT_LT(acmr(ordered, a), 0.75);
  EXPECT_GT(acmr(unordered, b), 0.75) << "the test no longer tells the orders apart";
}

TEST(GpuOrder, ChangesNothingDrawnAndKeepsEveryVertex) {
  for (const Refine r : {Refine::uniform, Refine::none}) {
    ConvertOptions on = refined(true), off = refined(false);
    on.refine = off.refine = r;
    if (r == Refine::none) on.tolerance = off.tolerance = std::nullopt;
    const Scene ordered = converted(on), unordered = converted(off);
    ASSERT_EQ(ordered.document.meshes.size(), unordered.document.meshes.size());
    ASSERT_EQ(ordered.document.meshes.size(), 3u) << "the box is no longer duplicated";
    for (std::size_t m = 0; m < ordered.document.meshes.size(); ++m) {
      const tinygltf::Primitive& a = ordered.document.meshes[m].primitives[0];
      const tinygltf::Primitive& b = unordered.document.meshes[m].primitives[0];
      ASSERT_TRUE(a.attributes.count("_POSITION4D")) << "mesh " << m;
      ASSERT_EQ(a.attributes.size(), b.attributes.size());
      ASSERT_EQ(a.targets.size(), b.targets.size());
      EXPECT_EQ(ordered.data[std::size_t(a.attributes.at("POSITION"))].count,
                unordered.data[std::size_t(b.attributes.at("POSITION"))].count);
      EXPECT_EQ(drawn_triangles(ordered, a), drawn_triangles(unordered, b)) << "mesh " << m;
      EXPECT_LT(acmr(ordered, a), acmr(unordered, b)) << "mesh " << m << " was not reordered";
    }
    const CheckResult check = check_converted(ordered, r == Refine::none ? 0 : 2e-4);
    EXPECT_TRUE(check.failures.empty()) << refine_name(r) << ": " << check.failures.front();
  }
}

TEST(GpuOrder, IsTheSameEveryTimeAndForEveryThreadCount) {
  ConvertOptions o = refined(true);
  o.threads = 1;
  const std::vector<char> once = file_bytes(converted(o), "gpu_order_1");
  EXPECT_EQ(once, file_bytes(converted(o), "gpu_order_1b"));
  o.threads = 2;
  EXPECT_EQ(once, file_bytes(converted(o), "gpu_order_2"));
  o.gpu_order = false;
  EXPECT_NE(once, file_bytes(converted(o), "gpu_order_off"));
}

}  // namespace
}  // namespace curvify::test
