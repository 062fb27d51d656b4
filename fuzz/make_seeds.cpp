// curvify_fuzz_seeds ASSETS OUT [MAX_LEN]: seed corpora for the fuzzers, made at run time
// from the models in ASSETS (scripts/fuzz.sh: the repository's tests/data) and from the
// feature scenes of curvify-samples (a mesh of several primitives in a node hierarchy,
// instancing, morph targets, a skin; written as .gltf, .glb and Draco-compressed .gltf).
// Writes OUT/<target>/ for
//   gltf     every .gltf, its external buffers inlined as data: URIs and its external images
//            replaced by a PNG signature (the fuzzers' input folder holds only the input)
//   glb      every .glb
//   obj, mtl every .obj and .mtl
//   draco    each KHR_draco_mesh_compression buffer view, after the layout byte that
//            draco_fuzzer.cpp reads
//   convert  the gltf and obj seeds of at most 16 KiB
// Only files of at most MAX_LEN bytes (default 65536) are kept.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "curvify/io.h"
#include "scene_builder.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                            std::uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out.push_back(t[(v >> (6 * k)) & 63]);
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

// "Models/Box/glTF-Draco/Box.gltf" -> "Models_Box_glTF-Draco_Box.gltf" (ASCII only).
std::string seed_name(const fs::path& relative) {
  std::string s = relative.generic_string();
  for (char& c : s)
    if (c == '/' || std::uint8_t(c) >= 0x80 || c == ' ') c = '_';
  return s;
}

bool is_data_uri(const std::string& uri) {
  return uri.rfind("data:", 0) == 0;
}

// Must match kLayouts in draco_fuzzer.cpp (attribute names in Draco id order).
const std::vector<std::vector<std::string>> kLayouts = {
    {"NORMAL", "POSITION"},
    {"NORMAL", "POSITION", "TEXCOORD_0"},
    {"JOINTS_0", "NORMAL", "POSITION", "WEIGHTS_0"},
    {"JOINTS_0", "NORMAL", "POSITION", "TEXCOORD_0", "WEIGHTS_0"},
    {"TEXCOORD_0", "NORMAL", "TANGENT", "POSITION"},
};

// Every regular file under root, sorted, with the seed name it gets (prefix + its path).
std::vector<std::pair<fs::path, std::string>> files_under(const fs::path& root,
                                                          const std::string& prefix) {
  std::vector<std::pair<fs::path, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file())
      files.push_back({e.path(), prefix + seed_name(e.path().lexically_relative(root))});
  std::sort(files.begin(), files.end());
  return files;
}

// The feature scenes into folder: NAME.gltf (+ .bin, images), NAME.glb, NAME-draco.gltf.
void write_feature_scenes(const fs::path& folder) {
  fs::create_directories(folder);
  curvify::WriteOptions draco;
  draco.draco.enabled = true;
  for (const char* name : curvify::samples::feature_scene_names) {
    const curvify::Scene scene = curvify::samples::make_feature_scene(name);
    curvify::write_scene(scene, folder / (std::string(name) + ".gltf"));
    curvify::write_scene(scene, folder / (std::string(name) + ".glb"));
    curvify::write_scene(scene, folder / (std::string(name) + "-draco.gltf"), draco);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: curvify_fuzz_seeds ASSETS OUT [MAX_LEN]\n");
    return 1;
  }
  const fs::path assets = argv[1], out = argv[2];
  const std::size_t max_len = argc > 3 ? std::stoul(argv[3]) : 65536;
  std::error_code ec;
  if (!fs::is_directory(assets, ec)) {
    std::fprintf(stderr, "curvify_fuzz_seeds: %s is not a folder\n", assets.c_str());
    return 1;
  }
  for (const char* t : {"gltf", "glb", "obj", "mtl", "draco", "convert"})
    fs::create_directories(out / t);
  const fs::path scenes = out / "feature-scenes";
  try {
    write_feature_scenes(scenes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvify_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  auto files = files_under(assets, "");
  for (auto& f : files_under(scenes, "features_")) files.push_back(std::move(f));
  int counts[6] = {};
  auto keep = [&](int kind, const char* folder, const std::string& name, const std::string& bytes) {
    if (bytes.empty() || bytes.size() > max_len) return;
    write_text(out / folder / name, bytes);
    ++counts[kind];
    if (kind <= 2 && bytes.size() <= 16384) {  // gltf, glb, obj: small ones also seed convert
      write_text(out / "convert" / name, bytes);
      ++counts[5];
    }
  };
  for (const auto& [file, name] : files) {
    const std::string ext = file.extension().string();
    if (ext == ".glb" || ext == ".obj" || ext == ".mtl") {
      if (fs::file_size(file) > max_len) continue;
      const int kind = ext == ".glb" ? 1 : ext == ".obj" ? 2 : 3;
      keep(kind, ext.c_str() + 1, name, read_text(file));
      continue;
    }
    if (ext != ".gltf") continue;
    json j;
    try {
      j = json::parse(read_text(file));
    } catch (const json::exception&) {
      continue;
    }
    std::vector<std::string> buffers;
    bool complete = true;
    for (auto& b : j.value("buffers", json::array())) {
      const std::string uri = b.value("uri", "");
      if (is_data_uri(uri)) {
        buffers.push_back({});  // already inline (Draco payloads are only taken from .bin files)
        continue;
      }
      const fs::path bin = file.parent_path() / uri;
      if (uri.empty() || !fs::is_regular_file(bin, ec)) {
        complete = false;
        buffers.push_back({});
        continue;
      }
      buffers.push_back(read_text(bin));
    }
    if (!complete) continue;
    // Draco payloads.
    for (const auto& mesh : j.value("meshes", json::array()))
      for (const auto& prim : mesh.value("primitives", json::array())) {
        if (!prim.contains("extensions") ||
            !prim["extensions"].contains("KHR_draco_mesh_compression"))
          continue;
        const json& d = prim["extensions"]["KHR_draco_mesh_compression"];
        std::vector<std::pair<int, std::string>> by_id;
        for (auto it = d["attributes"].begin(); it != d["attributes"].end(); ++it)
          by_id.push_back({it.value().get<int>(), it.key()});
        std::sort(by_id.begin(), by_id.end());
        std::vector<std::string> names;
        for (const auto& [id, n] : by_id) names.push_back(n);
        const auto layout = std::find(kLayouts.begin(), kLayouts.end(), names);
        if (layout == kLayouts.end()) continue;
        int index_kind = 1;  // UNSIGNED_SHORT
        if (prim.contains("indices")) {
          const int ct =
              j["accessors"][prim["indices"].get<std::size_t>()].value("componentType", 5123);
          index_kind = ct == 5121 ? 0 : ct == 5125 ? 2 : 1;
        }
        const json& view = j["bufferViews"][d["bufferView"].get<std::size_t>()];
        const std::string& buffer = buffers.at(view["buffer"].get<std::size_t>());
        const std::size_t offset = view.value("byteOffset", std::size_t(0)),
                          length = view["byteLength"];
        if (offset + length > buffer.size()) continue;
        const char selector = char(std::size_t(layout - kLayouts.begin()) +
                                   kLayouts.size() * std::size_t(index_kind));
        keep(4, "draco", name + ".draco", selector + buffer.substr(offset, length));
      }
    // The .gltf with everything inlined.
    for (std::size_t i = 0; i < buffers.size(); ++i)
      if (!buffers[i].empty())
        j["buffers"][i]["uri"] = "data:application/octet-stream;base64," + base64(buffers[i]);
    if (j.contains("images"))
      for (auto& image : j["images"])
        if (image.contains("uri") && !is_data_uri(image["uri"].get<std::string>()))
          image["uri"] = "data:image/png;base64,iVBORw0KGgo=";
    keep(0, "gltf", name, j.dump(1));
  }
  fs::remove_all(scenes, ec);
  std::printf(
      "curvify_fuzz_seeds: %d gltf, %d glb, %d obj, %d mtl, %d draco, %d convert seeds in %s\n",
      counts[0], counts[1], counts[2], counts[3], counts[4], counts[5], out.c_str());
  return 0;
}
