// The vertex-cache and vertex-fetch figures of written files (docs/benchmarks.md, "GPU order"):
// for each file, over its indexed triangle primitives, the average cache miss ratio (ACMR,
// vertex-shader runs per triangle) of meshopt_analyzeVertexCache as stored, for a FIFO cache of
// 16 vertices (warp 0, primitive group 0) and for the 32/32/32 model of a warp-based GPU, and
// the overfetch ratio of meshopt_analyzeVertexFetch (bytes fetched / vertex bytes, 64-byte
// lines). `bound` is vertices per triangle, the ACMR of a cache that never misses twice.
// The totals weight each primitive by its triangles: misses over triangles.
// Usage: curvify_bench_gpu_order FILE.glb...
#include <meshoptimizer.h>

#include <cstdio>
#include <exception>

#include "curvify/io.h"

namespace {

struct Totals {
  double triangles = 0, vertices = 0, misses16 = 0, misses32 = 0, fetched = 0, vertex_bytes = 0;
  void add(const Totals& t) {
    triangles += t.triangles, vertices += t.vertices, misses16 += t.misses16,
        misses32 += t.misses32;
    fetched += t.fetched, vertex_bytes += t.vertex_bytes;
  }
  void print(const char* name) const {
    std::printf("%-28s %10.0f %8.3f %8.3f %8.3f %8.3f\n", name, triangles, vertices / triangles,
                misses16 / triangles, misses32 / triangles, fetched / vertex_bytes);
  }
};

Totals measure(const curvify::Scene& scene) {
  Totals t;
  for (const auto& mesh : scene.document.meshes)
    for (const auto& p : mesh.primitives) {
      if ((p.mode >= 0 && p.mode != TINYGLTF_MODE_TRIANGLES) || p.indices < 0) continue;
      const auto position = p.attributes.find("POSITION");
      if (position == p.attributes.end()) continue;
      const std::size_t vertices = scene.data[std::size_t(position->second)].count;
      std::size_t stride = 0;
      for (const auto& [name, acc] : p.attributes)
        stride += scene.data[std::size_t(acc)].element_size();
      const std::vector<std::uint32_t> idx = scene.data[std::size_t(p.indices)].to_indices();
      if (idx.empty() || vertices == 0) continue;
      const double triangles = double(idx.size() / 3);
      const auto c16 = meshopt_analyzeVertexCache(idx.data(), idx.size(), vertices, 16, 0, 0);
      const auto c32 = meshopt_analyzeVertexCache(idx.data(), idx.size(), vertices, 32, 32, 32);
      const auto f = meshopt_analyzeVertexFetch(idx.data(), idx.size(), vertices, stride);
      t.triangles += triangles, t.vertices += double(vertices);
      t.misses16 += c16.acmr * triangles, t.misses32 += c32.acmr * triangles;
      t.fetched += double(f.bytes_fetched), t.vertex_bytes += double(vertices * stride);
    }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("%-28s %10s %8s %8s %8s %8s\n", "file", "triangles", "bound", "acmr16", "acmr32",
              "overfetch");
  Totals all;
  for (int i = 1; i < argc; ++i) try {
      const Totals t = measure(curvify::read_scene(argv[i]));
      t.print(argv[i]);
      all.add(t);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", argv[i], e.what());
      return 1;
    }
  if (argc > 2) all.print("all");
  return 0;
}
