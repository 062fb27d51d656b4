// Writes the benchmark scenes (scenes.h) as .glb files into a folder, plus a large uniform
// floor (1000 x 1000 vertices) for the memory figure.
#include <cstdio>
#include <filesystem>

#include "curvify/io.h"
#include "scenes.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: curvify_bench_scenes OUTPUT_FOLDER\n");
    return 1;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  try {
    for (const auto& name : curvify::bench::scene_names) {
      curvify::write_scene(curvify::bench::make_scene(name), out / (name + ".glb"));
      std::printf("%s\n", (out / (name + ".glb")).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvify_bench_scenes: %s\n", e.what());
    return 1;
  }
  return 0;
}
