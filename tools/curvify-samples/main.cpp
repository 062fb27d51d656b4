// curvify-samples: writes the project's sample scenes (Euclidean glTF) into a folder.
//   curvify-samples OUTPUT_DIR [NAME...] [--features] [--gltf]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "curvify/io.h"
#include "scene_builder.h"

namespace {

// Exit codes (docs/exit-codes.md, the same for every curvify tool).
constexpr int kOk = 0, kUsage = 1, kOutput = 4;

bool is_feature_scene(const std::string& name) {
  const auto& f = curvify::samples::feature_scene_names;
  return std::find(f.begin(), f.end(), name) != f.end();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curvify-samples 0.1.0: writes the project's Euclidean sample scenes (lattice, lego, museum, "
      "space, walker) or, with --features, its feature scenes (vehicle, instanced, morphed, "
      "skinned; "
      "docs/samples.md) as .glb, or .gltf with --gltf, into OUTPUT_DIR and prints each path.\n"
      "Exit codes (docs/exit-codes.md): 0 ok, 1 usage, 4 a file could not be written."};
  app.set_version_flag("--version", "curvify-samples 0.1.0");
  std::filesystem::path out_dir;
  std::vector<std::string> names, known;
  for (const char* n : curvify::samples::sample_names) known.emplace_back(n);
  for (const char* n : curvify::samples::feature_scene_names) known.emplace_back(n);
  bool gltf = false, features = false;
  app.add_option("output", out_dir, "Folder to write into (created if missing)")->required();
  app.add_option("names", names,
                 "Scenes to write, samples or feature scenes (default: the five samples)")
      ->check(CLI::IsMember(known));
  app.add_flag("--features", features,
               "Write the feature scenes (all four, unless NAMEs are given)");
  app.add_flag("--gltf", gltf, "Write .gltf with a .bin beside it instead of .glb");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  if (names.empty()) {
    if (features)
      names.assign(curvify::samples::feature_scene_names.begin(),
                   curvify::samples::feature_scene_names.end());
    else
      names.assign(curvify::samples::sample_names.begin(), curvify::samples::sample_names.end());
  }
  try {
    std::filesystem::create_directories(out_dir);
    for (const auto& name : names) {
      const auto file = out_dir / (name + (gltf ? ".gltf" : ".glb"));
      curvify::write_scene(is_feature_scene(name) ? curvify::samples::make_feature_scene(name)
                                                  : curvify::samples::make_sample(name),
                           file);
      std::printf("%s\n", file.string().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvify-samples: %s\n", e.what());
    return kOutput;
  }
  return kOk;
}
