// curvify-samples: writes the project's sample scenes (Euclidean glTF) into a folder.
//   curvify-samples OUTPUT_DIR [NAME...] [--gltf]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "curvify/io.h"
#include "scene_builder.h"

int main(int argc, char** argv) {
  CLI::App app{
      "curvify-samples 0.1.0: writes the project's Euclidean sample scenes (lattice, lego, museum, "
      "space; docs/samples.md) as .glb, or .gltf with --gltf, into OUTPUT_DIR and prints each path.\n"
      "Exit codes: 0 ok, 1 usage, 3 a sample could not be written."};
  app.set_version_flag("--version", "curvify-samples 0.1.0");
  std::filesystem::path out_dir;
  std::vector<std::string> names;
  bool gltf = false;
  app.add_option("output", out_dir, "Folder to write into (created if missing)")->required();
  app.add_option("names", names, "Samples to write (default: all)")
      ->check(CLI::IsMember(std::vector<std::string>(curvify::samples::sample_names.begin(),
                                                     curvify::samples::sample_names.end())));
  app.add_flag("--gltf", gltf, "Write .gltf with a .bin beside it instead of .glb");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  if (names.empty()) names.assign(curvify::samples::sample_names.begin(), curvify::samples::sample_names.end());
  try {
    std::filesystem::create_directories(out_dir);
    for (const auto& name : names) {
      const auto file = out_dir / (name + (gltf ? ".gltf" : ".glb"));
      curvify::write_scene(curvify::samples::make_sample(name), file);
      std::printf("%s\n", file.string().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvify-samples: %s\n", e.what());
    return 3;
  }
  return 0;
}
