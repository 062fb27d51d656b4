// The files a read would open besides the input itself (io.h, referenced_files): for tools
// that write next to their inputs and must never overwrite one of them.
#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "curvify/io.h"
#include "io_internal.h"

namespace curvify {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string read_prefix(const fs::path& file, std::size_t limit) {
  std::ifstream in(file, std::ios::binary);
  std::string text(limit, '\0');
  in.read(text.data(), std::streamsize(limit));
  text.resize(std::size_t(in.gcount()));
  return text;
}

// The JSON of a .gltf, or the JSON chunk of a .glb; "" when there is none.
std::string gltf_json(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) return {};
  std::string head = read_prefix(file, 20);
  if (head.size() >= 20 && head.compare(0, 4, "glTF") == 0) {
    std::uint32_t length = 0;
    std::memcpy(&length, head.data() + 12, 4);  // little-endian hosts (as the writer assumes)
    if (std::uintmax_t(length) + 20 > size) return {};
    return read_prefix(file, 20 + std::size_t(length)).substr(20);
  }
  return read_prefix(file, std::size_t(size));
}

void add_gltf_references(const fs::path& file, std::set<fs::path>& out) {
  const nlohmann::json j = nlohmann::json::parse(gltf_json(file), nullptr, false);
  if (!j.is_object()) return;
  for (const char* kind : {"buffers", "images"}) {
    const auto it = j.find(kind);
    if (it == j.end() || !it->is_array()) continue;
    for (const auto& item : *it) {
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.empty() || io::is_data_uri(uri)) continue;
      try {
        out.insert(
            io::resolve_uri(uri, file.parent_path(), true, file.string()).lexically_normal());
      } catch (const Error&) {
        // Not a file reference (another scheme): nothing to protect.
      }
    }
  }
}

// A reference as an OBJ or MTL writes it: '\' as '/', leading "./" dropped.
fs::path obj_reference(std::string written, const fs::path& folder) {
  std::replace(written.begin(), written.end(), '\\', '/');
  while (written.size() > 2 && written[0] == '.' && written[1] == '/') written.erase(0, 2);
  const fs::path p(written);
  return (p.is_absolute() ? p : folder / p).lexically_normal();
}

std::vector<std::string> words_after_keyword(const std::string& line, std::string& keyword) {
  std::istringstream tokens(line);
  tokens >> keyword;
  std::vector<std::string> words;
  for (std::string w; tokens >> w;) words.push_back(w);
  return words;
}

void add_obj_references(const fs::path& file, std::set<fs::path>& out) {
  std::ifstream obj(file, std::ios::binary);
  for (std::string line; std::getline(obj, line);) {
    std::string keyword;
    const auto words = words_after_keyword(line, keyword);
    if (keyword != "mtllib") continue;
    for (const std::string& name : words) {
      const fs::path mtl = obj_reference(name, file.parent_path());
      if (!out.insert(mtl).second) continue;
      std::ifstream in(mtl, std::ios::binary);
      for (std::string m; std::getline(in, m);) {
        std::string k;
        const auto args = words_after_keyword(m, k);
        k = lower(k);
        const bool map = k.rfind("map_", 0) == 0 || k == "bump" || k == "norm" || k == "disp" ||
                         k == "decal" || k == "refl";
        if (map && !args.empty()) out.insert(obj_reference(args.back(), mtl.parent_path()));
      }
    }
  }
}

}  // namespace

std::vector<fs::path> referenced_files(const fs::path& file) {
  std::set<fs::path> out;
  const std::string ext = lower(file.extension().string());
  if (ext == ".gltf" || ext == ".glb")
    add_gltf_references(file, out);
  else if (ext == ".obj")
    add_obj_references(file, out);
  return {out.begin(), out.end()};
}

}  // namespace curvify
