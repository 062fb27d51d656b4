// Throughput of adaptive refinement (output triangles a second, one core) and of porting
// (convert_scene with --refine none), in memory, on the benchmark scenes.
#include <benchmark/benchmark.h>

#include "scenes.h"

namespace {

using namespace curvify;

// Adaptive refinement of a floor far from the origin (R = 10, hyperbolic), alone.
void BM_RefineFloor(benchmark::State& state, Refine mode) {
  const bench::Grid g = bench::grid({30, -1, 0}, 40, 8);
  const Patch patch{g.positions, g.indices};
  RefineParams params;
  params.radius = 10;
  params.tolerance = 1.0 / double(state.range(0));
  std::size_t triangles = 0;
  for (auto _ : state) {
    const RefineResult r = refine_triangles(std::span(&patch, 1), params, mode);
    triangles += r.patches[0].indices.size() / 3;
    benchmark::DoNotOptimize(r.patches[0].indices.data());
  }
  state.SetItemsProcessed(std::int64_t(triangles));
  state.counters["output_triangles"] =
      benchmark::Counter(double(triangles) / double(state.iterations()));
}
// BM_RefineFloor/N: tolerance 1 / N.
BENCHMARK_CAPTURE(BM_RefineFloor, adaptive, Refine::adaptive)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RefineFloor, compact, Refine::compact)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);

// The whole conversion (bake, refine, interpolate attributes, port) of a benchmark scene;
// BM_ConvertScene/NAME/T: T threads (ConvertOptions::threads).
void BM_ConvertScene(benchmark::State& state, const std::string& name, Refine refine,
                     double tolerance) {
  std::size_t triangles = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Scene s = bench::make_scene(name);
    state.ResumeTiming();
    ConvertOptions o;
    o.radius = 10;
    o.refine = refine;
    if (refine != Refine::none) o.tolerance = tolerance;
    o.threads = unsigned(state.range(0));
    triangles += convert_scene(s, o).triangles_out;
  }
  state.SetItemsProcessed(std::int64_t(triangles));
  state.counters["output_triangles"] =
      benchmark::Counter(double(triangles) / double(state.iterations()));
}
BENCHMARK_CAPTURE(BM_ConvertScene, floor_far_adaptive, "floor_far", Refine::adaptive, 0.001)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConvertScene, floor_far_compact, "floor_far", Refine::compact, 0.001)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConvertScene, floors_adaptive, "floors", Refine::adaptive, 0.002)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConvertScene, room_adaptive, "room", Refine::adaptive, 0.0005)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
// Meshes refined in parallel: the eight far floors at tolerance 0.001, wall time.
BENCHMARK_CAPTURE(BM_ConvertScene, floors8_adaptive, "floors8", Refine::adaptive, 0.001)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Porting alone: a 1000 x 1000 vertex floor (2M triangles) with --refine none.
void BM_PortLargeFloor(benchmark::State& state) {
  const bench::Grid g = bench::grid({0, 0, 0}, 20, 999);
  std::size_t vertices = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Scene s;
    s.document.scenes.emplace_back();
    std::vector<float> p, n;
    for (const Vec3& v : g.positions) {
      p.insert(p.end(), {float(v.x), float(v.y), float(v.z)});
      n.insert(n.end(), {0.f, 1.f, 0.f});
    }
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, p));
    prim.attributes["NORMAL"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, n));
    prim.indices = s.add_accessor(AccessorData::from_indices(g.indices));
    s.document.meshes.emplace_back().primitives.push_back(prim);
    s.document.nodes.emplace_back().mesh = 0;
    s.document.scenes[0].nodes.push_back(0);
    state.ResumeTiming();
    ConvertOptions o;
    o.radius = 10;
    o.refine = Refine::none;
    o.threads = unsigned(state.range(0));
    vertices += convert_scene(s, o).vertices_out;
  }
  state.SetItemsProcessed(std::int64_t(vertices));
}
// BM_PortLargeFloor/T: T threads (ConvertOptions::threads), wall time.
BENCHMARK(BM_PortLargeFloor)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
