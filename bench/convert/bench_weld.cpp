// Welding with meshoptimizer's meshopt_generateVertexRemap against the project's hand-written
// hashing (issue 21; docs/benchmarks.md, "Vertex welding"), on the same data, checking that both
// give the same ids (first-appearance order) before timing:
// - the refiner's weld_positions (lib/convert/src/linear.cpp): double positions of a triangle
//   soup, as the refiner and the uniform refinement build their input;
// - the OBJ reader's corner map (lib/io/src/obj/obj_reader.h, VertexMap): v/vt/vn corners of a
//   grid with smooth normals (one corner per position) and with face normals (six per position).
//   The reader looks a corner up through its position's last vertex first and hashes only
//   corners that this misses (ObjReader::add_vertex, reproduced here as `owner`).
// Usage: curvify_bench_weld [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "convert_internal.h"
#include "obj/obj_reader.h"

namespace {

using curvify::Vec3;
using curvify::io::obj::Corner;
using curvify::io::obj::no_index;
using curvify::io::obj::VertexMap;

constexpr int kCells = 400;  // 320,000 triangles, 960,000 corners

// The corners of a kCells x kCells grid, two triangles a cell, in row order.
template <typename F>
void for_each_corner(F&& f) {
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      const int a = i * (kCells + 1) + j, b = a + kCells + 1;
      const int cell = i * kCells + j;
      f(a, 2 * cell), f(b, 2 * cell), f(b + 1, 2 * cell);
      f(a, 2 * cell + 1), f(b + 1, 2 * cell + 1), f(a + 1, 2 * cell + 1);
    }
}

std::vector<Vec3> soup() {
  std::vector<Vec3> out;
  for_each_corner([&](int v, int) {
    out.push_back({0.01 * (v % (kCells + 1)), 0.25, -0.01 * (v / (kCells + 1))});
  });
  return out;
}

std::vector<Corner> corners(bool face_normals) {
  std::vector<Corner> out;
  for_each_corner([&](int v, int face) {
    out.push_back({std::uint32_t(v), std::uint32_t(v), std::uint32_t(face_normals ? face : v)});
  });
  return out;
}

std::vector<std::uint32_t> meshopt_weld(const void* data, std::size_t count, std::size_t size) {
  std::vector<std::uint32_t> remap(count);
  meshopt_generateVertexRemap(remap.data(), nullptr, count, data, count, size);
  return remap;
}

std::vector<std::uint32_t> weld_by_meshopt(const std::vector<Vec3>& positions,
                                           std::vector<Vec3>& welded) {
  std::vector<Vec3> canonical(positions.size());  // -0 == +0, as weld_positions compares
  for (std::size_t i = 0; i < positions.size(); ++i)
    canonical[i] = curvify::convert_detail::canonical_zero(positions[i]);
  std::vector<std::uint32_t> ids = meshopt_weld(canonical.data(), canonical.size(), sizeof(Vec3));
  welded.clear();
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == welded.size()) welded.push_back(canonical[i]);
  return ids;
}

// The OBJ reader's scheme for one primitive (ObjReader::add_vertex).
std::vector<std::uint32_t> weld_by_reader(const std::vector<Corner>& in,
                                          std::vector<Corner>& vertices) {
  struct Owner {
    std::uint32_t vertex = no_index;
  };
  std::vector<Owner> owner;
  VertexMap map;
  vertices.clear();
  std::vector<std::uint32_t> ids;
  ids.reserve(in.size());
  for (const Corner& c : in) {
    if (c.v >= owner.size()) owner.resize(c.v + 1);
    Owner& o = owner[c.v];
    if (o.vertex != no_index && vertices[o.vertex] == c) {
      ids.push_back(o.vertex);
      continue;
    }
    std::uint32_t id = map.find(c, vertices);
    if (id == no_index) {
      id = std::uint32_t(vertices.size());
      vertices.push_back(c);
      if (o.vertex != no_index)
        map.insert(id, vertices);
      else
        o.vertex = id;
    }
    ids.push_back(id);
  }
  return ids;
}

std::vector<std::uint32_t> weld_corners_by_meshopt(const std::vector<Corner>& in,
                                                   std::vector<Corner>& vertices) {
  std::vector<std::uint32_t> ids = meshopt_weld(in.data(), in.size(), sizeof(Corner));
  vertices.clear();
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == vertices.size()) vertices.push_back(in[i]);
  return ids;
}

void require(bool same, const char* what) {
  if (!same) {
    std::fprintf(stderr, "bench_weld: %s: meshopt gives other ids\n", what);
    std::exit(1);
  }
}

void BM_WeldPositions_Hand(benchmark::State& state) {
  const std::vector<Vec3> in = soup();
  std::vector<Vec3> a, b;
  require(curvify::convert_detail::weld_positions(in, a) == weld_by_meshopt(in, b) && a == b,
          "weld_positions");
  for (auto _ : state) benchmark::DoNotOptimize(curvify::convert_detail::weld_positions(in, a));
  state.SetItemsProcessed(state.iterations() * std::int64_t(in.size()));
}
void BM_WeldPositions_Meshopt(benchmark::State& state) {
  const std::vector<Vec3> in = soup();
  std::vector<Vec3> b;
  for (auto _ : state) benchmark::DoNotOptimize(weld_by_meshopt(in, b));
  state.SetItemsProcessed(state.iterations() * std::int64_t(in.size()));
}
void BM_ObjCorners_Hand(benchmark::State& state) {
  const std::vector<Corner> in = corners(state.range(0) != 0);
  std::vector<Corner> a, b;
  require(weld_by_reader(in, a) == weld_corners_by_meshopt(in, b) && a == b, "obj corners");
  for (auto _ : state) benchmark::DoNotOptimize(weld_by_reader(in, a));
  state.SetItemsProcessed(state.iterations() * std::int64_t(in.size()));
}
void BM_ObjCorners_Meshopt(benchmark::State& state) {
  const std::vector<Corner> in = corners(state.range(0) != 0);
  std::vector<Corner> b;
  for (auto _ : state) benchmark::DoNotOptimize(weld_corners_by_meshopt(in, b));
  state.SetItemsProcessed(state.iterations() * std::int64_t(in.size()));
}

BENCHMARK(BM_WeldPositions_Hand)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WeldPositions_Meshopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObjCorners_Hand)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("face_normals")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObjCorners_Meshopt)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("face_normals")
    ->Unit(benchmark::kMillisecond);

}  // namespace
