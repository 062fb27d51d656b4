// Writes every sample model as .glb, as .gltf (+ .bin + images), as Draco-compressed .glb and
// as meshopt-compressed .glb and .gltf
// into OUT, for scripts/validate.sh to check. Usage: curvify_write_samples ASSETS OUT.
// OUT is emptied first, so that a later test never validates what an earlier run left.
// Exit codes: 0 written, 1 a read or write failed or ASSETS holds no model, 2 usage.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "curvify/io.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: curvify_write_samples ASSETS OUT\n";
    return 2;
  }
  const fs::path assets = argv[1], out = argv[2];
  std::error_code ec;
  fs::remove_all(out, ec);
  std::vector<fs::path> files;
  if (fs::is_directory(assets, ec))
    for (const auto& e : fs::recursive_directory_iterator(assets))
      if (e.is_regular_file() &&
          (e.path().extension() == ".gltf" || e.path().extension() == ".glb"))
        files.push_back(e.path());
  if (files.empty()) {
    std::cerr << "curvify_write_samples: no .gltf or .glb under " << assets << "\n";
    return 1;
  }
  std::sort(files.begin(), files.end());
  int failures = 0;
  for (const auto& file : files) {
    const fs::path folder = out / fs::relative(file.parent_path(), assets);
    const std::string stem = file.stem().string() + (file.extension() == ".glb" ? "-glb" : "-gltf");
    try {
      curvify::ReadOptions options;
      options.warn = [](const std::string& w) { std::cerr << "warning: " << w << "\n"; };
      const curvify::Scene scene = curvify::read_scene(file, options);
      fs::create_directories(folder / stem);
      curvify::write_scene(scene, folder / (stem + ".glb"));
      curvify::write_scene(scene, folder / stem / (stem + ".gltf"));
      curvify::WriteOptions draco;
      draco.draco.enabled = true;
      curvify::write_scene(scene, folder / (stem + "-draco.glb"), draco);
      curvify::WriteOptions meshopt;
      meshopt.meshopt.enabled = true;
      curvify::write_scene(scene, folder / (stem + "-meshopt.glb"), meshopt);
      curvify::write_scene(scene, folder / stem / (stem + "-meshopt.gltf"), meshopt);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      ++failures;
    }
  }
  std::cout << "wrote " << files.size() - std::size_t(failures) << " of " << files.size()
            << " samples to " << out << "\n";
  return failures ? 1 : 0;
}
