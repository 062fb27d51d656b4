// Porting throughput: port_points_and_normals (and port_points) over 1M random vertices per
// geometry, positions within 3 curved units of the origin, random unit normals.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "curvify/kernel.h"

namespace {

using curvify::Geometry;
using curvify::Vec3;
using curvify::Vec4;

constexpr size_t kCount = 1 << 20;

struct Input {
  std::vector<Vec3> positions, normals;
  Input() : positions(kCount), normals(kCount) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.7, 1.7);
    std::normal_distribution<double> n;
    for (size_t i = 0; i < kCount; ++i) {
      positions[i] = {u(rng), u(rng), u(rng)};
      normals[i] = curvify::normalize(Vec3{n(rng), n(rng), n(rng)});
    }
  }
};

const Input& input() {
  static const Input in;
  return in;
}

void BM_PortPointsAndNormals(benchmark::State& state) {
  const Geometry g = static_cast<Geometry>(state.range(0));
  const Input& in = input();
  std::vector<Vec4> points(kCount), normals(kCount);
  for (auto _ : state) {
    curvify::port_points_and_normals(g, in.positions, in.normals, points, normals);
    benchmark::DoNotOptimize(points.data());
    benchmark::DoNotOptimize(normals.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kCount));
  state.SetLabel(std::string(curvify::geometry_name(g)));
}

void BM_PortPoints(benchmark::State& state) {
  const Geometry g = static_cast<Geometry>(state.range(0));
  const Input& in = input();
  std::vector<Vec4> points(kCount);
  for (auto _ : state) {
    curvify::port_points(g, in.positions, points);
    benchmark::DoNotOptimize(points.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kCount));
  state.SetLabel(std::string(curvify::geometry_name(g)));
}

// 0 euclidean, 1 elliptic, 2 spherical, 3 hyperbolic (enum order).
BENCHMARK(BM_PortPointsAndNormals)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PortPoints)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
