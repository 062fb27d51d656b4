// ConvertOptions::max_memory: the memory budget that stops refinement (through the triangle
// cap it implies) with an error that names it, and leaves conversions within it unchanged.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "../convert/convert_checks.h"

namespace curvify::test {
namespace {

// The error's text, and the limit it names (Limit::none without an error).
std::string error_of(Scene s, const ConvertOptions& o, Limit* limit = nullptr) {
  try {
    convert_scene(s, o);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::budget) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos)
        << "the library names no flag: " << e.what();
    if (limit) *limit = e.limit();
    return e.what();
  }
  if (limit) *limit = Limit::none;
  return "";
}

// A 40 x 40 grid 30 units out at radius 10, to tolerance 1e-4: thousands of triangles.
Scene far_grid() {
  Scene s = empty_scene();
  s.source = "far_grid.gltf";
  add_node(s, add_mesh(s, grid({30, 0, 0}, 40, 1)));
  return s;
}

ConvertOptions fine() {
  ConvertOptions o;
  o.radius = 10;
  o.tolerance = 1e-4;
  return o;
}

TEST(MemoryBudget, TriangleCapFromBytes) {
  EXPECT_EQ(memory_triangle_cap(0), std::numeric_limits<std::size_t>::max());
  EXPECT_EQ(memory_triangle_cap(kBytesPerOutputTriangle * 1000), 1000u);
  EXPECT_EQ(memory_triangle_cap(kBytesPerOutputTriangle * 1000 + 164), 1000u);
  EXPECT_EQ(memory_triangle_cap(1), 1u);  // never 0, which would refuse every scene
}

TEST(MemoryBudget, RefinementStopsWithAnErrorNamingTheBudget) {
  ConvertOptions o = fine();
  o.max_memory = kBytesPerOutputTriangle * 1000;
  Limit limit{};
  const std::string e = error_of(far_grid(), o, &limit);
  ASSERT_FALSE(e.empty()) << "no error";
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  for (const char* part :
       {"far_grid.gltf", "meshes[0]", "about 1000 triangles", "memory budget of 165000 bytes"})
    EXPECT_NE(e.find(part), std::string::npos) << part << " not in: " << e;
  EXPECT_EQ(limit, Limit::memory) << e;
  EXPECT_EQ(e.find("triangle limit"), std::string::npos) << e;
}

TEST(MemoryBudget, TheSmallerLimitIsNamed) {
  ConvertOptions o = fine();
  o.max_memory = kBytesPerOutputTriangle * 100'000;
  o.max_triangles = 1000;
  Limit limit{};
  const std::string e = error_of(far_grid(), o, &limit);
  EXPECT_EQ(limit, Limit::triangles) << e;
  EXPECT_NE(e.find("the triangle limit"), std::string::npos) << e;
  EXPECT_EQ(e.find("memory budget"), std::string::npos) << e;
}

TEST(MemoryBudget, ASceneLargerThanTheBudgetBeforeRefinement) {
  Scene s = empty_scene();
  s.source = "cube.gltf";
  add_node(s, add_mesh(s, cube({}, 1)));  // 12 triangles
  ConvertOptions o;
  o.refine = Refine::none;
  o.max_memory = kBytesPerOutputTriangle * 10;
  Limit limit{};
  const std::string e = error_of(s, o, &limit);
  for (const char* part :
       {"cube.gltf", "the scene has 12 triangles", "about 10 triangles", "memory budget"})
    EXPECT_NE(e.find(part), std::string::npos) << part << " not in: " << e;
  EXPECT_EQ(limit, Limit::memory) << e;
}

TEST(MemoryBudget, ConversionsWithinTheBudgetAreUnchanged) {
  // A unit cube at radius 2 refines to a few hundred triangles.
  auto near_cube = [] {
    Scene s = empty_scene();
    add_node(s, add_mesh(s, cube({}, 1)));
    return s;
  };
  Scene unlimited = near_cube(), budgeted = near_cube();
  ConvertOptions o;
  o.radius = 2;
  o.tolerance = 1e-3;
  const ConvertReport a = convert_scene(unlimited, o);
  o.max_memory = kBytesPerOutputTriangle * (a.triangles_out + 1);
  const ConvertReport b = convert_scene(budgeted, o);
  EXPECT_GT(a.triangles_out, a.triangles_in);  // it did refine
  EXPECT_EQ(a.triangles_out, b.triangles_out);
  EXPECT_EQ(unlimited.data.size(), budgeted.data.size());
  for (std::size_t i = 0; i < unlimited.data.size() && i < budgeted.data.size(); ++i)
    EXPECT_EQ(unlimited.data[i].bytes, budgeted.data[i].bytes) << "accessor " << i;
  // One triangle less than it needs, and it stops.
  o.max_memory = kBytesPerOutputTriangle * (a.triangles_out - 1);
  Scene again = near_cube();
  Limit limit{};
  EXPECT_NE(error_of(std::move(again), o, &limit).find("memory budget"), std::string::npos);
  EXPECT_EQ(limit, Limit::memory);
}

}  // namespace
}  // namespace curvify::test
