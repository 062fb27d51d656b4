// read_scene: one entry point for every input format, chosen by the file's extension.
#include <algorithm>

#include "curvify/io.h"

namespace curvify {

Scene read_scene(const std::filesystem::path& file, const ReadOptions& options) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".gltf" || ext == ".glb") return read_gltf(file, options);
  if (ext == ".obj") return read_obj(file, options);
  throw Error(file.string() + ": unsupported file type '" + ext + "' (use .gltf, .glb or .obj)");
}

}  // namespace curvify
