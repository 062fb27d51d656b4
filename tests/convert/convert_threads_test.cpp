// ConvertOptions::threads (the tool's --threads) changes how long a conversion takes, never its
// result: the written file is byte for byte the same for 1, 2 and 4 threads, on scenes of many
// meshes and primitives (which refine in parallel) and on one large primitive (which ports in
// pieces), and a conversion that fails fails with the same message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "convert_checks.h"
#include "curvify/io.h"

namespace curvify::test {
namespace {

std::vector<char> converted_bytes(Scene (*make)(), ConvertOptions options, unsigned threads,
                                  ConvertReport* report = nullptr) {
  Scene s = make();
  options.threads = threads;
  const ConvertReport r = convert_scene(s, options);
  if (report) *report = r;
  const auto file = std::filesystem::path(::testing::TempDir()) /
                    ("threads_" + std::to_string(threads) + "_" +
                     std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".glb");
  write_scene(s, file);
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(file);
  return bytes;
}

// Meshes of several primitives at several distances, one instanced, one mirrored (a negative
// scale: winding flipped), one with a morph target, one of lines, the vehicle's seams.
Scene many_meshes() {
  Scene s = vehicle_scene();
  for (int k = 0; k < 6; ++k) {
    const double d = 2.0 + 1.5 * k;
    const int mesh = add_mesh(s, grid({0, 0, 0}, 2, 3 + k));
    add_primitive(s, mesh, subdivided_box({0, 0.5, 0}, {0.5, 0.5, 0.5}, 2));
    add_node(s, mesh, {d, -0.5, 0.3 * k}, axis_angle({0, 1, 0}, 0.4 * k),
             k == 3 ? Vec3{-1, 1, 1} : Vec3{1, 1, 1});
    if (k == 1) add_node(s, mesh, {-d, -0.5, 1});
  }
  MeshSpec morph = grid({0, 0, 0}, 1, 4);
  morph.target_positions.push_back(std::vector<float>(morph.positions.size(), 0.1f));
  add_node(s, add_mesh(s, morph), {0, 1, 3});
  MeshSpec lines;
  lines.positions = {0, 0, 0, 3, 0, 0, 3, 0, 3, 0, 0, 3};
  lines.mode = 3;  // LINE_STRIP
  add_node(s, add_mesh(s, lines), {1, -1, -4});
  return s;
}

// One primitive of 300 x 300 quads (180,000 triangles).
Scene large_grid() {
  Scene s = empty_scene();
  add_node(s, add_mesh(s, grid({3, -1, 2}, 6, 300)));
  return s;
}

void expect_same_for_every_thread_count(Scene (*make)(), const ConvertOptions& options) {
  ConvertReport one_report;
  const std::vector<char> one = converted_bytes(make, options, 1, &one_report);
  ASSERT_FALSE(one.empty());
  for (const unsigned threads : {2u, 4u}) {
    ConvertReport r;
    const std::vector<char> many = converted_bytes(make, options, threads, &r);
    EXPECT_TRUE(many == one) << threads << " threads wrote " << many.size() << " bytes, 1 thread "
                             << one.size() << " bytes (or the same count, different bytes)";
    EXPECT_EQ(r.triangles_out, one_report.triangles_out);
    EXPECT_EQ(r.vertices_out, one_report.vertices_out);
    EXPECT_EQ(r.max_deviation, one_report.max_deviation);
    EXPECT_EQ(r.max_curved_distance, one_report.max_curved_distance);
    EXPECT_EQ(r.warnings, one_report.warnings);
  }
}

TEST(ConvertThreads, ManyMeshesWriteTheSameBytesForEveryThreadCount) {
  for (const Refine mode : {Refine::adaptive, Refine::compact, Refine::uniform, Refine::none})
    for (const Placement placement : {Placement::object, Placement::world}) {
      SCOPED_TRACE(std::string(refine_name(mode)) + ", " + std::string(placement_name(placement)));
      ConvertOptions o;
      o.radius = 4;
      o.refine = mode;
      o.placement = placement;
      if (mode != Refine::none) o.tolerance = mode == Refine::uniform ? 0.01 : 0.002;
      expect_same_for_every_thread_count(many_meshes, o);
    }
}

TEST(ConvertThreads, ALargePrimitiveWritesTheSameBytesForEveryThreadCount) {
  for (const Refine mode : {Refine::none, Refine::adaptive})
    for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic}) {
      SCOPED_TRACE(std::string(refine_name(mode)) + ", " + std::string(geometry_name(g)));
      ConvertOptions o;
      o.radius = 10;
      o.geometry = g;
      o.refine = mode;
      if (mode != Refine::none) o.tolerance = 0.001;
      expect_same_for_every_thread_count(large_grid, o);
    }
}

// The triangle cap: each mesh refines against the cap as if the others kept their input, and
// the sum is checked in mesh order, so the mesh named and the number are the same. Caps between
// the input and the output count fail in different meshes, in their own refinement or in the sum.
TEST(ConvertThreads, AFailedRefinementFailsTheSameWayForEveryThreadCount) {
  ConvertOptions o;
  o.radius = 4;
  o.tolerance = 0.0005;
  Scene full = many_meshes();
  const ConvertReport r = convert_scene(full, o);
  ASSERT_GT(r.triangles_out, r.triangles_in + 100);
  for (const double share : {0.05, 0.3, 0.6, 0.95}) {
    o.max_triangles =
        r.triangles_in + std::size_t(share * double(r.triangles_out - r.triangles_in));
    SCOPED_TRACE("cap " + std::to_string(o.max_triangles));
    std::string first;
    for (const unsigned threads : {1u, 2u, 4u}) {
      Scene s = many_meshes();
      o.threads = threads;
      try {
        convert_scene(s, o);
        ADD_FAILURE() << "converted within the cap";
      } catch (const Error& e) {
        EXPECT_EQ(e.limit(), Limit::triangles);
        if (first.empty()) first = e.what();
        EXPECT_EQ(std::string(e.what()), first) << threads << " threads";
      }
    }
    EXPECT_NE(first.find("needs more than"), std::string::npos) << first;
  }
}

}  // namespace
}  // namespace curvify::test
