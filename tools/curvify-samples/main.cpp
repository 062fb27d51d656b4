// curvify-samples: writes the project's sample scenes (Euclidean glTF) into a folder.
//   curvify-samples OUTPUT_DIR [NAME...]
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "curvify/io.h"
#include "scene_builder.h"

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr, "usage: curvify-samples OUTPUT_DIR [lattice|lego|museum|space ...] [--gltf]\n"
                         "Writes the sample scenes as .glb (or .gltf with --gltf) into OUTPUT_DIR.\n");
    return argc < 2 ? 1 : 0;
  }
  const std::filesystem::path out_dir = argv[1];
  std::vector<std::string> names;
  std::string extension = ".glb";
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--gltf")
      extension = ".gltf";
    else
      names.emplace_back(argv[i]);
  }
  if (names.empty()) names.assign(curvify::samples::sample_names.begin(), curvify::samples::sample_names.end());
  try {
    std::filesystem::create_directories(out_dir);
    for (const auto& name : names) {
      const auto file = out_dir / (name + extension);
      curvify::write_scene(curvify::samples::make_sample(name), file);
      std::printf("%s\n", file.string().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvify-samples: %s\n", e.what());
    return 3;
  }
  return 0;
}
