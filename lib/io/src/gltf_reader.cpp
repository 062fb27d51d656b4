// Reading glTF 2.0 (.gltf with external files or data: URIs, and .glb) into a Scene.
//
// The order of work is what keeps a hostile file harmless:
//  1. the GLB container is checked here (chunk lengths against the file size);
//  2. the JSON is parsed with nlohmann and the parts that lead to reads are checked: integer
//     fields, buffer sizes, buffer views against their buffers, URIs against the asset's
//     folder. Every external file and data: URI is loaded by us, and the JSON handed to
//     tinygltf names them by tokens that our file-system callbacks serve, so tinygltf
//     itself never touches the file system;
//  3. tinygltf builds the document (all of glTF's object kinds, extensions, extras);
//  4. every reference is checked (check_document), then every accessor against its buffer
//     view, before any data is copied; then accessors are decoded into packed arrays,
//     Draco is decoded, quantized attributes are made float, index values and positions
//     are checked, and strips and fans become triangle lists.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "io_internal.h"

namespace curvify {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using io::index_name;
using io::mul_add;

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;
constexpr std::uint64_t kMaxJsonInteger = std::uint64_t(1) << 53;
constexpr int kMaxJsonDepth = 512;  // glTF itself needs 8; extras may nest more

std::uint32_t read_u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

std::string first_line(const std::string& text) {
  auto end = text.find('\n');
  std::string line = text.substr(0, end);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

bool is_mesh_attribute_to_dequantize(const std::string& name) {
  return name == "POSITION" || name == "NORMAL" || name == "TANGENT" ||
         name.rfind("TEXCOORD_", 0) == 0;
}

struct ImageSource {
  bool has_uri = false;
  bool embedded = false;  // data: URI
  std::string original_uri;
  std::string mime_type;
  std::vector<std::uint8_t> bytes;
  bool missing = false;
  int buffer_view = -1;  // the image lies in this bufferView
};

class GltfReader {
 public:
  GltfReader(const fs::path& file, const ReadOptions& options)
      : file_(file), what_(file.string()), options_(options),
        folder_(file.parent_path().empty() ? fs::path(".") : file.parent_path()) {}

  Scene read();

  // tinygltf file-system callbacks: tinygltf is given no buffers and no image files to load,
  // so these refuse everything.
  static bool file_exists(const std::string&, void*) { return false; }
  static std::string expand_file_path(const std::string& path, void*) { return path; }
  static bool read_whole_file(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
    if (err) *err = "file access is disabled";
    return false;
  }
  static bool write_whole_file(std::string*, const std::string&, const std::vector<unsigned char>&,
                               void*) {
    return false;
  }
  static bool load_image_data(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                              const unsigned char*, int, void*) {
    return true;  // image bytes are taken from their buffer views after validation
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw Error(what_ + ": " + where + (where.empty() ? "" : ": ") + why);
  }
  void warn(const std::string& message) const {
    if (options_.warn) options_.warn(what_ + ": " + message);
  }
  const std::uint8_t* view_data(const tinygltf::Model& m, int view) const {
    const auto& v = m.bufferViews[std::size_t(view)];
    return buffers_[std::size_t(v.buffer)].data() + v.byteOffset;
  }
  void charge_external(std::uint64_t bytes, const std::string& where) {
    if (bytes > options_.max_bytes || external_bytes_ > options_.max_bytes - bytes)
      fail(where, "external data exceeds the limit of " + std::to_string(options_.max_bytes) + " bytes");
    external_bytes_ += bytes;
  }
  void charge_decoded(std::uint64_t count, std::uint64_t element, const std::string& where) {
    std::uint64_t total = 0;
    if (!mul_add(count, element, decoded_bytes_, total) || total > options_.max_bytes)
      fail(where, "decoded data would exceed the limit of " + std::to_string(options_.max_bytes) + " bytes");
    decoded_bytes_ = total;
  }

  void read_container(json& root);
  void check_integers(const json& root) const;
  void prepare_buffers(json& root);
  void prepare_images(json& root);
  void detach_unviewed_indices(json& root);
  void load_document(const json& root, tinygltf::Model& model);

  void check_buffer_views(const tinygltf::Model& m) const;
  void check_accessor(const tinygltf::Model& m, std::size_t i) const;
  AccessorData decode_accessor(const tinygltf::Model& m, std::size_t i) const;
  void decode_draco(Scene& scene);
  void dequantize(Scene& scene);
  void check_primitives(const Scene& scene) const;
  void triangulate_strips_and_fans(Scene& scene);
  void finish_images(tinygltf::Model& m);

  fs::path file_;
  std::string what_;
  const ReadOptions& options_;
  fs::path folder_;
  // The buffers' bytes: the mapped .glb or .bin files, or decoded data: URIs. tinygltf never
  // sees them (nor copies them).
  io::MappedFile file_map_;
  std::vector<io::MappedFile> mappings_;
  std::vector<std::vector<std::uint8_t>> owned_;
  std::vector<std::span<const std::uint8_t>> buffers_;
  std::vector<ImageSource> images_;
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, int>> detached_indices_;
  std::uint64_t external_bytes_ = 0;
  std::uint64_t decoded_bytes_ = 0;
  // GLB: where the BIN chunk lies in the file.
  bool glb_ = false;
  bool has_bin_ = false;
  std::uint64_t bin_offset_ = 0;
  std::uint64_t bin_length_ = 0;
  std::set<std::size_t> draco_accessors_;  // filled from Draco data, not from buffer views
  std::vector<std::pair<std::size_t, std::size_t>> draco_primitives_;
};

// ---- 1. container and JSON ------------------------------------------------------------------

void GltfReader::read_container(json& root) {
  file_map_ = io::MappedFile(file_, options_.max_bytes, what_);
  const std::span<const std::uint8_t> file = file_map_.bytes();
  const std::uint64_t size = file.size();
  if (size == 0) fail("", "file is empty");
  std::string ext = file_.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  std::string_view json_text;
  if (size >= 4 && read_u32(file.data()) == kGlbMagic) {
    glb_ = true;
    if (size < 20)
      fail("GLB", "file is " + std::to_string(size) + " bytes, too short for a GLB header and a chunk (20 bytes)");
    const std::uint32_t version = read_u32(file.data() + 4);
    const std::uint32_t length = read_u32(file.data() + 8);
    if (version != 2) fail("GLB", "container version " + std::to_string(version) + " is not supported (only 2)");
    if (length > size)
      fail("GLB", "header declares " + std::to_string(length) + " bytes but the file has " +
                      std::to_string(size) + " (truncated?)");
    if (length < 20) fail("GLB", "header declares " + std::to_string(length) + " bytes, too few for a JSON chunk");
    if (length < size) warn("GLB: " + std::to_string(size - length) + " bytes after the declared length ignored");
    const std::uint32_t json_length = read_u32(file.data() + 12);
    if (read_u32(file.data() + 16) != kChunkJson) fail("GLB", "the first chunk is not a JSON chunk");
    if (std::uint64_t(json_length) > std::uint64_t(length) - 20)
      fail("GLB", "JSON chunk of " + std::to_string(json_length) + " bytes runs past the end of the file (" +
                      std::to_string(length) + " bytes)");
    json_text = {reinterpret_cast<const char*>(file.data()) + 20, json_length};
    while (!json_text.empty() && json_text.back() == '\0') json_text.remove_suffix(1);  // NUL padding seen in the wild
    // Further chunks: the first BIN chunk is the buffer, unknown ones are skipped (spec).
    std::uint64_t offset = 20 + std::uint64_t(json_length);
    while (offset + 8 <= length) {
      const std::uint64_t chunk_length = read_u32(file.data() + offset);
      const std::uint32_t type = read_u32(file.data() + offset + 4);
      if (chunk_length > std::uint64_t(length) - offset - 8)
        fail("GLB", "chunk of " + std::to_string(chunk_length) + " bytes at offset " + std::to_string(offset) +
                        " runs past the end of the file (" + std::to_string(length) + " bytes)");
      if (type == kChunkBin && !has_bin_) {
        has_bin_ = true;
        bin_offset_ = offset + 8;
        bin_length_ = chunk_length;
      }
      offset += 8 + chunk_length;
    }
    if (offset < length) warn("GLB: " + std::to_string(length - offset) + " stray bytes after the last chunk ignored");
  } else {
    if (ext == ".glb") fail("GLB", "not a GLB file (the first 4 bytes are not 'glTF')");
    json_text = {reinterpret_cast<const char*>(file.data()), file.size()};
  }
  if (json_text.size() >= 3 && json_text.substr(0, 3) == "\xEF\xBB\xBF") {
    warn("JSON starts with a byte order mark; ignored");
    json_text.remove_prefix(3);
  }
  // nlohmann's parser does not recurse, but copying and dumping a JSON value and tinygltf's
  // reading of it do: nesting is bounded so that a small file cannot overflow the stack.
  int depth = 0;
  for (std::size_t i = 0, in_string = 0; i < json_text.size(); ++i) {
    const char c = json_text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = 0;
    } else if (c == '"') {
      in_string = 1;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        fail("", "invalid JSON: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    root = json::parse(json_text.begin(), json_text.end());
  } catch (const json::exception& e) {
    // parse_error: "[json.exception.parse_error.101] parse error at line 1, column 2: ...";
    // out_of_range.406 for a number beyond double's range ("number overflow parsing '3E4962'").
    std::string why = e.what();
    if (auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);
    fail("", "invalid JSON: " + io::printable(why, 400));
  }
  if (!root.is_object()) fail("", "JSON root is not an object");
}

// ---- 2. checks and preparation on the JSON ------------------------------------------------

// The integer-valued properties that index arrays or size reads: they must be non-negative
// integers that fit in an int (tinygltf stores them as int and would truncate silently).
void GltfReader::check_integers(const json& root) const {
  auto check = [&](const json& obj, const char* key, const std::string& where, bool required) {
    if (!obj.is_object()) fail(where, "is not a JSON object");
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(where, std::string("required property '") + key + "' is missing");
      return;
    }
    const json& v = *it;
    const bool integral = v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0) ||
                          (v.is_number_float() && v.get<double>() >= 0 &&
                           v.get<double>() == std::floor(v.get<double>()));
    double value = v.is_number() ? v.get<double>() : -1;
    if (!integral || value > double(std::numeric_limits<int>::max()))
      fail(where + "." + key, v.dump() + " is not a non-negative integer");
  };
  auto check_size = [&](const json& obj, const char* key, const std::string& where, bool required) {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(where, std::string("required property '") + key + "' is missing");
      return;
    }
    const json& v = *it;
    const bool ok = v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0) ||
                    (v.is_number_float() && v.get<double>() >= 0 && v.get<double>() == std::floor(v.get<double>()) &&
                     v.get<double>() <= double(kMaxJsonInteger));
    if (!ok) fail(where + "." + key, v.dump() + " is not a non-negative integer");
  };
  auto array = [&](const char* name) -> const json& {
    static const json empty = json::array();
    auto it = root.find(name);
    if (it == root.end()) return empty;
    if (!it->is_array()) fail(name, "is not an array");
    return *it;
  };
  auto each_int = [&](const json& obj, const char* key, const std::string& where) {
    auto it = obj.find(key);
    if (it == obj.end()) return;
    if (!it->is_array()) fail(where + "." + key, "is not an array");
    for (std::size_t k = 0; k < it->size(); ++k) {
      json holder = {{"v", (*it)[k]}};
      check(holder, "v", where + "." + key + "[" + std::to_string(k) + "]", true);
    }
  };
  const json& buffers = array("buffers");
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const auto where = index_name("buffers", i);
    if (!buffers[i].is_object()) fail(where, "is not a JSON object");
    check_size(buffers[i], "byteLength", where, true);
  }
  const json& views = array("bufferViews");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto where = index_name("bufferViews", i);
    check(views[i], "buffer", where, true);
    check_size(views[i], "byteOffset", where, false);
    check_size(views[i], "byteLength", where, true);
    check(views[i], "byteStride", where, false);
  }
  const json& accessors = array("accessors");
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const auto where = index_name("accessors", i);
    const json& a = accessors[i];
    check(a, "bufferView", where, false);
    check_size(a, "byteOffset", where, false);
    check(a, "componentType", where, true);
    check_size(a, "count", where, true);
    if (!a.contains("type") || !a["type"].is_string()) fail(where, "required property 'type' is missing or not a string");
    if (auto s = a.find("sparse"); s != a.end()) {
      check(*s, "count", where + ".sparse", true);
      if (!s->contains("indices") || !s->contains("values")) fail(where + ".sparse", "needs 'indices' and 'values'");
      check((*s)["indices"], "bufferView", where + ".sparse.indices", true);
      check((*s)["indices"], "byteOffset", where + ".sparse.indices", false);
      check((*s)["indices"], "componentType", where + ".sparse.indices", true);
      check((*s)["values"], "bufferView", where + ".sparse.values", true);
      check((*s)["values"], "byteOffset", where + ".sparse.values", false);
    }
  }
  const json& meshes = array("meshes");
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const auto where = index_name("meshes", i);
    if (!meshes[i].is_object() || !meshes[i].contains("primitives") || !meshes[i]["primitives"].is_array())
      fail(where, "has no 'primitives' array");
    const json& prims = meshes[i]["primitives"];
    for (std::size_t j = 0; j < prims.size(); ++j) {
      const auto pw = where + "." + index_name("primitives", j);
      check(prims[j], "indices", pw, false);
      check(prims[j], "material", pw, false);
      check(prims[j], "mode", pw, false);
      if (!prims[j].contains("attributes") || !prims[j]["attributes"].is_object())
        fail(pw, "has no 'attributes' object");
      for (auto it = prims[j]["attributes"].begin(); it != prims[j]["attributes"].end(); ++it)
        check(prims[j]["attributes"], it.key().c_str(), pw + ".attributes", true);
      if (auto t = prims[j].find("targets"); t != prims[j].end() && t->is_array())
        for (std::size_t k = 0; k < t->size(); ++k)
          if ((*t)[k].is_object())
            for (auto it = (*t)[k].begin(); it != (*t)[k].end(); ++it)
              check((*t)[k], it.key().c_str(), pw + "." + index_name("targets", k), true);
    }
  }
  const json& nodes = array("nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto where = index_name("nodes", i);
    for (const char* key : {"mesh", "skin", "camera"}) check(nodes[i], key, where, false);
    each_int(nodes[i], "children", where);
  }
  const json& skins = array("skins");
  for (std::size_t i = 0; i < skins.size(); ++i) {
    const auto where = index_name("skins", i);
    check(skins[i], "inverseBindMatrices", where, false);
    check(skins[i], "skeleton", where, false);
    each_int(skins[i], "joints", where);
  }
  const json& animations = array("animations");
  for (std::size_t i = 0; i < animations.size(); ++i) {
    const auto where = index_name("animations", i);
    if (!animations[i].is_object()) fail(where, "is not a JSON object");
    if (auto s = animations[i].find("samplers"); s != animations[i].end() && s->is_array())
      for (std::size_t j = 0; j < s->size(); ++j) {
        check((*s)[j], "input", where + "." + index_name("samplers", j), true);
        check((*s)[j], "output", where + "." + index_name("samplers", j), true);
      }
    if (auto c = animations[i].find("channels"); c != animations[i].end() && c->is_array())
      for (std::size_t j = 0; j < c->size(); ++j) {
        const auto cw = where + "." + index_name("channels", j);
        check((*c)[j], "sampler", cw, true);
        // tinygltf keeps a channel without a target (it animates nothing and is written back
        // invalid) and drops one whose target has no node: refuse the first, say the second.
        auto t = (*c)[j].find("target");
        if (t == (*c)[j].end() || !t->is_object()) fail(cw, "required property 'target' is missing or not an object");
        if (!t->contains("path") || !(*t)["path"].is_string())
          fail(cw + ".target", "required property 'path' is missing or not a string");
        check(*t, "node", cw + ".target", false);
        if (!t->contains("node"))
          warn(cw + ".target: no node (a target that an extension defines is not supported); channel dropped");
      }
  }
  const json& textures = array("textures");
  for (std::size_t i = 0; i < textures.size(); ++i) {
    check(textures[i], "source", index_name("textures", i), false);
    check(textures[i], "sampler", index_name("textures", i), false);
  }
  const json& images = array("images");
  for (std::size_t i = 0; i < images.size(); ++i) check(images[i], "bufferView", index_name("images", i), false);
  const json& scenes = array("scenes");
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (!scenes[i].is_object()) fail(index_name("scenes", i), "is not a JSON object");
    each_int(scenes[i], "nodes", index_name("scenes", i));
  }
  if (root.contains("scene")) check(root, "scene", "document", false);
}

void GltfReader::prepare_buffers(json& root) {
  if (!root.contains("buffers")) return;
  json& buffers = root["buffers"];
  std::vector<std::uint64_t> lengths;
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    json& b = buffers[i];
    const auto where = index_name("buffers", i);
    const std::uint64_t length = b["byteLength"].get<std::uint64_t>();
    if (length == 0) fail(where, "byteLength is 0 (a buffer holds at least one byte)");
    if (length > options_.max_bytes)
      fail(where, "byteLength " + std::to_string(length) + " exceeds the limit of " + std::to_string(options_.max_bytes));
    lengths.push_back(length);
    std::span<const std::uint8_t> bytes;
    if (!b.contains("uri")) {
      if (!glb_ || i != 0) fail(where, "has no uri (only the first buffer of a .glb may lack one)");
      if (!has_bin_) fail(where, "refers to the GLB's BIN chunk, but the file has none");
      if (length > bin_length_)
        fail(where, "byteLength " + std::to_string(length) + " is larger than the GLB's BIN chunk (" +
                        std::to_string(bin_length_) + " bytes)");
      if (bin_length_ - length > 3)
        warn(where + ": BIN chunk is " + std::to_string(bin_length_ - length) + " bytes longer than byteLength");
      bytes = file_map_.bytes().subspan(std::size_t(bin_offset_), std::size_t(length));
    } else {
      if (!b["uri"].is_string()) fail(where + ".uri", "is not a string");
      const std::string uri = b["uri"].get<std::string>();
      if (io::is_data_uri(uri)) {
        std::string mime;
        owned_.push_back(io::decode_data_uri(uri, mime, what_ + ": " + where));
        bytes = owned_.back();
      } else {
        const fs::path path = io::resolve_uri(uri, folder_, options_.allow_external_uris, what_ + ": " + where);
        const std::uint64_t budget = options_.max_bytes - std::min(options_.max_bytes, external_bytes_);
        mappings_.emplace_back(path, budget, what_ + ": " + where + ": uri '" + io::printable(uri) + "'");
        bytes = mappings_.back().bytes();
      }
      if (bytes.size() < length)
        fail(where, "uri holds " + std::to_string(bytes.size()) + " bytes but byteLength is " + std::to_string(length));
      if (bytes.size() > length) {
        if (bytes.size() - length > 3)
          warn(where + ": data is " + std::to_string(bytes.size() - length) + " bytes longer than byteLength; ignored");
        bytes = bytes.first(std::size_t(length));
      }
    }
    if (b.contains("uri")) charge_external(length, where);
    buffers_.push_back(bytes);
  }
  if (!root.contains("bufferViews")) return;
  const json& views = root["bufferViews"];
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto where = index_name("bufferViews", i);
    const auto buffer = views[i]["buffer"].get<std::uint64_t>();
    if (buffer >= lengths.size())
      fail(where, "buffer refers to buffers[" + std::to_string(buffer) + "] but there are " +
                      std::to_string(lengths.size()) + " buffers");
    const std::uint64_t offset = views[i].value("byteOffset", std::uint64_t(0));
    const std::uint64_t length = views[i]["byteLength"].get<std::uint64_t>();
    if (length == 0) fail(where, "byteLength is 0");
    if (offset > lengths[buffer] || length > lengths[buffer] - offset)
      fail(where, "byteOffset " + std::to_string(offset) + " + byteLength " + std::to_string(length) +
                      " reads past " + index_name("buffers", buffer) + " (" + std::to_string(lengths[buffer]) + " bytes)");
    if (views[i].contains("byteStride")) {
      const auto stride = views[i]["byteStride"].get<std::uint64_t>();
      if (stride < 4 || stride > 252 || stride % 4 != 0)
        fail(where, "byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..252");
    }
  }
}

void GltfReader::prepare_images(json& root) {
  if (!root.contains("images")) return;
  json& images = root["images"];
  if (!images.is_array()) fail("images", "is not an array");
  const std::size_t view_count = root.contains("bufferViews") ? root["bufferViews"].size() : 0;
  images_.resize(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    json& image = images[i];
    const auto where = index_name("images", i);
    if (!image.is_object()) fail(where, "is not a JSON object");
    const bool has_uri = image.contains("uri"), has_view = image.contains("bufferView");
    if (has_uri == has_view) fail(where, "needs exactly one of 'uri' and 'bufferView'");
    ImageSource& src = images_[i];
    if (image.contains("mimeType") && image["mimeType"].is_string()) src.mime_type = image["mimeType"];
    if (has_view) {
      if (image["bufferView"].get<std::uint64_t>() >= view_count)
        fail(where, "bufferView refers to bufferViews[" + image["bufferView"].dump() + "] but there are " +
                        std::to_string(view_count) + " bufferViews");
      src.buffer_view = image["bufferView"].get<int>();
      image.erase("bufferView");
      image["uri"] = "curvify-image-" + std::to_string(i);
      continue;
    }
    if (!image["uri"].is_string()) fail(where + ".uri", "is not a string");
    src.has_uri = true;
    src.original_uri = image["uri"].get<std::string>();
    if (io::is_data_uri(src.original_uri)) {
      src.embedded = true;
      std::string mime;
      src.bytes = io::decode_data_uri(src.original_uri, mime, what_ + ": " + where);
      if (!mime.empty() && mime != "application/octet-stream") src.mime_type = mime;
      charge_external(src.bytes.size(), where);
    } else {
      const fs::path path =
          io::resolve_uri(src.original_uri, folder_, options_.allow_external_uris, what_ + ": " + where);
      std::error_code ec;
      if (!fs::exists(path, ec)) {
        src.missing = true;
        warn(where + ": uri '" + io::printable(src.original_uri) + "': file not found; kept as a reference");
      } else {
        const std::uint64_t budget = options_.max_bytes - std::min(options_.max_bytes, external_bytes_);
        src.bytes = io::read_file(path, budget, what_ + ": " + where + ": uri '" + io::printable(src.original_uri) + "'");
        charge_external(src.bytes.size(), where);
      }
    }
    // tinygltf keeps this string as the uri and loads nothing (TINYGLTF_NO_EXTERNAL_IMAGE).
    image["uri"] = "curvify-image-" + std::to_string(i);
  }
}

// tinygltf 2.7 insists that an indices accessor has a bufferView, which Draco-compressed
// primitives lack: hide such indices from it and put them back afterwards.
void GltfReader::detach_unviewed_indices(json& root) {
  if (!root.contains("meshes")) return;
  const json* accessors = root.contains("accessors") ? &root["accessors"] : nullptr;
  const std::size_t views = root.contains("bufferViews") ? root["bufferViews"].size() : 0;
  json& meshes = root["meshes"];
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    json& prims = meshes[i]["primitives"];
    for (std::size_t j = 0; j < prims.size(); ++j) {
      if (!prims[j].contains("indices")) continue;
      const auto index = prims[j]["indices"].get<std::uint64_t>();
      // (Out-of-range references are hidden too: check_document reports them clearly.)
      const bool viewed = accessors && index < accessors->size() && (*accessors)[index].contains("bufferView") &&
                          (*accessors)[index]["bufferView"].get<std::uint64_t>() < views;
      if (viewed) continue;
      detached_indices_.push_back({{i, j}, int(index)});
      prims[j].erase("indices");
    }
  }
}

void GltfReader::load_document(const json& root, tinygltf::Model& model) {
  tinygltf::TinyGLTF loader;
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
  loader.SetImageLoader(&GltfReader::load_image_data, nullptr);
  loader.SetFsCallbacks({&GltfReader::file_exists, &GltfReader::expand_file_path,
                         &GltfReader::read_whole_file, &GltfReader::write_whole_file, this});
  json without_buffers = root;
  without_buffers.erase("buffers");  // data is ours; tinygltf only describes
  const std::string text = without_buffers.dump();
  if (text.size() > std::numeric_limits<unsigned int>::max()) fail("", "JSON is larger than 4 GiB");
  std::string err, warnings;
  const bool ok = loader.LoadASCIIFromString(&model, &err, &warnings, text.data(),
                                             static_cast<unsigned int>(text.size()), "");
  if (!ok) fail("", first_line(err.empty() ? warnings : err));
  std::istringstream lines(warnings + err);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) warn(line);
  for (const auto& [where, index] : detached_indices_)
    model.meshes[where.first].primitives[where.second].indices = index;
  model.buffers.resize(buffers_.size());  // placeholders, for the reference checks
}

// ---- 4. checks and decoding on the document ----------------------------------------------

void GltfReader::check_buffer_views(const tinygltf::Model& m) const {
  for (std::size_t i = 0; i < m.bufferViews.size(); ++i) {
    const auto& v = m.bufferViews[i];
    const std::size_t size = buffers_[std::size_t(v.buffer)].size();
    if (v.byteOffset > size || v.byteLength > size - v.byteOffset)
      fail(index_name("bufferViews", i), "byteOffset " + std::to_string(v.byteOffset) + " + byteLength " +
                                             std::to_string(v.byteLength) + " reads past " +
                                             index_name("buffers", std::size_t(v.buffer)) + " (" +
                                             std::to_string(size) + " bytes)");
  }
}

void GltfReader::check_accessor(const tinygltf::Model& m, std::size_t i) const {
  const auto& a = m.accessors[i];
  const auto where = index_name("accessors", i);
  if (component_count(a.type) == 0) fail(where, "type " + std::to_string(a.type) + " is not an accessor type");
  if (component_size(a.componentType) == 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE ||
      a.componentType == TINYGLTF_COMPONENT_TYPE_INT)
    fail(where, "componentType " + std::to_string(a.componentType) + " is not a glTF component type");
  if (a.count == 0) fail(where, "count is 0 (an accessor holds at least one element)");
  if (draco_accessors_.count(i)) return;
  const std::uint64_t element = io::buffer_element_size(a.type, a.componentType);
  if (a.bufferView >= 0) {
    const auto& view = m.bufferViews[std::size_t(a.bufferView)];
    const std::uint64_t stride = view.byteStride ? view.byteStride : element;
    if (stride < element)
      fail(where, "byteStride " + std::to_string(stride) + " of " + index_name("bufferViews", std::size_t(a.bufferView)) +
                      " is smaller than the element size " + std::to_string(element));
    std::uint64_t end = 0;
    if (!mul_add(stride, a.count - 1, element, end) || end + a.byteOffset < end ||
        end + a.byteOffset > view.byteLength) {
      fail(where, std::string(a.byteOffset ? "byteOffset " + std::to_string(a.byteOffset) + " + " : "") + "count " +
                      std::to_string(a.count) + " x stride " + std::to_string(stride) + " reads past " +
                      index_name("bufferViews", std::size_t(a.bufferView)) + " (" +
                      std::to_string(view.byteLength) + " bytes)");
    }
  }
  if (a.sparse.isSparse) {
    const auto& s = a.sparse;
    const auto sw = where + ".sparse";
    if (s.count < 1 || std::uint64_t(s.count) > a.count)
      fail(sw, "count " + std::to_string(s.count) + " is not in 1..accessor count " + std::to_string(a.count));
    const int isize = component_size(s.indices.componentType);
    if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(sw + ".indices", "componentType " + std::to_string(s.indices.componentType) + " is not an unsigned integer type");
    auto check_range = [&](const std::string& part, int view_index, int offset, std::uint64_t size) {
      const auto& view = m.bufferViews[std::size_t(view_index)];
      std::uint64_t end = 0;
      if (offset < 0 || !mul_add(std::uint64_t(s.count), size, std::uint64_t(offset), end) || end > view.byteLength)
        fail(sw + "." + part, "byteOffset " + std::to_string(offset) + " + count " + std::to_string(s.count) + " x " +
                                  std::to_string(size) + " reads past " + index_name("bufferViews", std::size_t(view_index)) +
                                  " (" + std::to_string(view.byteLength) + " bytes)");
    };
    check_range("indices", s.indices.bufferView, s.indices.byteOffset, std::uint64_t(isize));
    check_range("values", s.values.bufferView, s.values.byteOffset, element);
  }
}

AccessorData GltfReader::decode_accessor(const tinygltf::Model& m, std::size_t i) const {
  const auto& a = m.accessors[i];
  AccessorData d;
  d.component_type = a.componentType;
  d.type = a.type;
  d.normalized = a.normalized && a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT;
  d.count = a.count;
  const std::size_t packed = d.element_size();
  const std::size_t element = io::buffer_element_size(a.type, a.componentType);
  if (a.bufferView >= 0) {
    const auto& view = m.bufferViews[std::size_t(a.bufferView)];
    const std::uint8_t* src = view_data(m, a.bufferView) + a.byteOffset;
    const std::size_t stride = view.byteStride ? view.byteStride : element;
    if (stride == packed && element == packed) {
      d.bytes.assign(src, src + a.count * packed);
    } else {
      d.bytes.resize(a.count * packed);
      io::unpack_elements(src, stride, a.count, a.type, a.componentType, d.bytes.data());
    }
  } else {
    d.bytes.assign(a.count * packed, 0);
  }
  if (a.sparse.isSparse) {
    const auto& s = a.sparse;
    const std::uint8_t* indices = view_data(m, s.indices.bufferView) + std::size_t(s.indices.byteOffset);
    const std::uint8_t* values = view_data(m, s.values.bufferView) + std::size_t(s.values.byteOffset);
    for (std::size_t k = 0; k < std::size_t(s.count); ++k) {
      std::uint32_t index = 0;
      switch (s.indices.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: index = indices[k]; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t v;
          std::memcpy(&v, indices + 2 * k, 2);
          index = v;
          break;
        }
        default: std::memcpy(&index, indices + 4 * k, 4); break;
      }
      if (index >= a.count)
        fail(index_name("accessors", i) + ".sparse.indices",
             "index " + std::to_string(index) + " (entry " + std::to_string(k) + ") is not below count " +
                 std::to_string(a.count));
      io::unpack_elements(values + k * element, element, 1, a.type, a.componentType, d.bytes.data() + index * packed);
    }
  }
  return d;
}

void GltfReader::decode_draco(Scene& scene) {
  auto& m = scene.document;
  for (const auto& [mi, pi] : draco_primitives_) {
    auto& prim = m.meshes[mi].primitives[pi];
    const auto where = index_name("meshes", mi) + "." + index_name("primitives", pi);
    const tinygltf::Value& ext = prim.extensions.at("KHR_draco_mesh_compression");
    const tinygltf::Value& view_value = ext.Get("bufferView");
    if (!view_value.IsInt() || view_value.Get<int>() < 0 || std::size_t(view_value.Get<int>()) >= m.bufferViews.size())
      fail(where + ": KHR_draco_mesh_compression", "bufferView is missing or out of range");
    const auto& view = m.bufferViews[std::size_t(view_value.Get<int>())];
    const std::span<const std::uint8_t> bytes(view_data(m, view_value.Get<int>()), view.byteLength);
    io::decode_draco_primitive(scene, prim, bytes, options_, decoded_bytes_, what_ + ": " + where);
  }
}

void GltfReader::dequantize(Scene& scene) {
  auto& m = scene.document;
  std::set<int> done;
  auto convert = [&](int index) {
    auto& a = m.accessors[std::size_t(index)];
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || !done.insert(index).second) return;
    const AccessorData& q = scene.data[std::size_t(index)];
    std::vector<float> values(q.count * std::size_t(q.components()));
    for (std::size_t e = 0; e < q.count; ++e)
      for (int c = 0; c < q.components(); ++c)
        values[e * std::size_t(q.components()) + std::size_t(c)] = float(q.get(e, c));
    scene.data[std::size_t(index)] = AccessorData::from_floats(q.type, values);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.normalized = false;
    a.minValues.clear();
    a.maxValues.clear();
  };
  for (auto& mesh : m.meshes)
    for (auto& prim : mesh.primitives) {
      for (const auto& [name, index] : prim.attributes)
        if (is_mesh_attribute_to_dequantize(name)) convert(index);
      for (const auto& target : prim.targets)
        for (const auto& [name, index] : target)
          if (is_mesh_attribute_to_dequantize(name)) convert(index);
    }
}

void GltfReader::check_primitives(const Scene& scene) const {
  const auto& m = scene.document;
  std::set<int> checked_positions;
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const auto& prim = m.meshes[mi].primitives[pi];
      const auto where = index_name("meshes", mi) + "." + index_name("primitives", pi);
      if (prim.attributes.empty()) fail(where, "has no attributes");
      std::size_t vertices = 0;
      std::string first;
      auto count_of = [&](const std::string& name, int index) {
        const std::size_t n = scene.data[std::size_t(index)].count;
        if (first.empty()) {
          first = name;
          vertices = n;
        } else if (n != vertices) {
          fail(where, "attribute " + name + " (" + index_name("accessors", std::size_t(index)) + ") has " +
                          std::to_string(n) + " elements but " + first + " has " + std::to_string(vertices));
        }
      };
      auto check_finite = [&](int index, const std::string& name) {
        if (!checked_positions.insert(index).second) return;
        const AccessorData& d = scene.data[std::size_t(index)];
        if (d.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT) return;
        const std::size_t n = d.count * std::size_t(d.components());
        for (std::size_t k = 0; k < n; ++k) {
          float v;
          std::memcpy(&v, d.bytes.data() + 4 * k, 4);
          if (!std::isfinite(v))
            fail(index_name("accessors", std::size_t(index)),
                 name + " of " + where + ": element " + std::to_string(k / std::size_t(d.components())) +
                     " is not finite (" + std::to_string(v) + ")");
        }
      };
      for (const auto& [name, index] : prim.attributes) {
        count_of(name, index);
        if (name == "POSITION") check_finite(index, name);
      }
      for (std::size_t t = 0; t < prim.targets.size(); ++t)
        for (const auto& [name, index] : prim.targets[t]) {
          count_of(index_name("targets", t) + "." + name, index);
          if (name == "POSITION") check_finite(index, index_name("targets", t) + ".POSITION");
        }
      if (prim.indices < 0) continue;
      const AccessorData& idx = scene.data[std::size_t(prim.indices)];
      const auto iw = index_name("accessors", std::size_t(prim.indices));
      if (idx.type != TINYGLTF_TYPE_SCALAR || idx.normalized ||
          (idx.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
           idx.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
           idx.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        fail(where, "indices " + iw + " are not SCALAR UNSIGNED_BYTE, _SHORT or _INT");
      auto check_range = [&](auto type_tag) {
        using T = decltype(type_tag);
        const std::uint8_t* p = idx.bytes.data();
        for (std::size_t k = 0; k < idx.count; ++k) {
          T v;
          std::memcpy(&v, p + k * sizeof(T), sizeof(T));
          if (std::size_t(v) >= vertices)
            fail(where, "index " + std::to_string(v) + " (" + iw + ", element " + std::to_string(k) +
                            ") is not below the vertex count " + std::to_string(vertices));
        }
      };
      if (idx.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) check_range(std::uint8_t{});
      if (idx.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) check_range(std::uint16_t{});
      if (idx.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) check_range(std::uint32_t{});
    }
}

// Triangle strips and fans as lists, after the glTF 2.0 spec (3.7.2.1 "Overview"):
// strip triangle i = (v_i, v_{i+1+i%2}, v_{i+2-i%2}), fan triangle i = (v_{i+1}, v_{i+2}, v_0).
void GltfReader::triangulate_strips_and_fans(Scene& scene) {
  auto& m = scene.document;
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      auto& prim = m.meshes[mi].primitives[pi];
      if (prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP && prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) continue;
      std::vector<std::uint32_t> v;
      if (prim.indices >= 0) {
        v = scene.data[std::size_t(prim.indices)].to_indices();
      } else {
        v.resize(scene.data[std::size_t(prim.attributes.begin()->second)].count);
        for (std::size_t k = 0; k < v.size(); ++k) v[k] = std::uint32_t(k);
      }
      std::vector<std::uint32_t> tris;
      const std::size_t n = v.size() >= 3 ? v.size() - 2 : 0;
      tris.reserve(3 * n);
      for (std::size_t i = 0; i < n; ++i) {
        if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
          tris.insert(tris.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
        } else {
          tris.insert(tris.end(), {v[i + 1], v[i + 2], v[0]});
        }
      }
      if (tris.empty()) {
        warn(index_name("meshes", mi) + "." + index_name("primitives", pi) + ": strip or fan of fewer than 3 vertices");
        continue;
      }
      const std::string name =
          prim.indices >= 0 ? m.accessors[std::size_t(prim.indices)].name : std::string();
      prim.indices = scene.add_accessor(AccessorData::from_indices(tris), name);
      prim.mode = TINYGLTF_MODE_TRIANGLES;
    }
}

void GltfReader::finish_images(tinygltf::Model& m) {
  for (std::size_t i = 0; i < m.images.size(); ++i) {
    auto& image = m.images[i];
    ImageSource& src = images_[i];
    if (src.buffer_view >= 0) {
      const std::uint8_t* p = view_data(m, src.buffer_view);
      image.image.assign(p, p + m.bufferViews[std::size_t(src.buffer_view)].byteLength);
      image.uri.clear();
    } else {
      image.image = std::move(src.bytes);
      image.uri = src.embedded ? std::string() : src.original_uri;
    }
    image.mimeType = src.mime_type;
    if (image.mimeType.empty()) image.mimeType = io::sniff_image_mime_type(image.image);
    if (image.mimeType.empty() && !image.image.empty())
      warn(index_name("images", i) + ": unknown image format (no mimeType, not PNG/JPEG/WebP/KTX2)");
    image.bufferView = -1;
    image.width = image.height = image.component = image.bits = image.pixel_type = -1;
    image.as_is = true;
  }
}

void remove_extension(std::vector<std::string>& list, const std::string& name) {
  list.erase(std::remove(list.begin(), list.end(), name), list.end());
}

Scene GltfReader::read() {
  json root;
  read_container(root);
  if (!root.contains("asset") || !root["asset"].is_object() || !root["asset"].contains("version") ||
      !root["asset"]["version"].is_string())
    fail("asset", "missing or without a version string (not a glTF 2.0 file?)");
  const std::string version = root["asset"]["version"];
  if (version.rfind("2.", 0) != 0) fail("asset.version", "'" + version + "' is not glTF 2.x");
  if (root.contains("extensionsRequired") && root["extensionsRequired"].is_array())
    for (const auto& name : root["extensionsRequired"])
      if (name == "EXT_meshopt_compression" || name == "KHR_meshopt_compression")
        fail("extensionsRequired", name.get<std::string>() + " is not supported");
  check_integers(root);
  prepare_buffers(root);
  prepare_images(root);
  detach_unviewed_indices(root);

  Scene scene;
  scene.source = file_;
  auto& m = scene.document;
  load_document(root, m);
  root = json();

  // Empty animations are invalid and tinygltf would not write them back.
  for (std::size_t i = m.animations.size(); i-- > 0;)
    if (m.animations[i].channels.empty()) {
      warn(index_name("animations", i) + ": no channels; dropped");
      m.animations.erase(m.animations.begin() + std::ptrdiff_t(i));
    }
  check_document(m, what_);
  check_buffer_views(m);

  // Draco primitives whose accessors all have uncompressed fallback data use that data.
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      auto& prim = m.meshes[mi].primitives[pi];
      auto it = prim.extensions.find("KHR_draco_mesh_compression");
      if (it == prim.extensions.end()) continue;
      std::vector<int> compressed;
      const auto& attributes = it->second.Get("attributes");
      if (attributes.IsObject())
        for (const auto& name : attributes.Keys())
          if (auto a = prim.attributes.find(name); a != prim.attributes.end()) compressed.push_back(a->second);
      if (prim.indices >= 0) compressed.push_back(prim.indices);
      const bool fallback = std::all_of(compressed.begin(), compressed.end(), [&](int a) {
        return m.accessors[std::size_t(a)].bufferView >= 0;
      });
      if (fallback) {
        prim.extensions.erase(it);
        continue;
      }
      draco_primitives_.push_back({mi, pi});
      for (int a : compressed) draco_accessors_.insert(std::size_t(a));
    }

  for (std::size_t i = 0; i < m.accessors.size(); ++i) check_accessor(m, i);
  scene.data.resize(m.accessors.size());
  for (std::size_t i = 0; i < m.accessors.size(); ++i) {
    if (draco_accessors_.count(i)) continue;
    const auto& a = m.accessors[i];
    charge_decoded(a.count, std::uint64_t(component_count(a.type)) * std::uint64_t(component_size(a.componentType)),
                   index_name("accessors", i));
    scene.data[i] = decode_accessor(m, i);
  }
  decode_draco(scene);
  finish_images(m);
  // From here on the scene holds everything: the buffers go.
  m.buffers.clear();
  m.bufferViews.clear();
  for (std::size_t i = 0; i < m.accessors.size(); ++i) {
    auto& a = m.accessors[i];
    a.bufferView = -1;
    a.byteOffset = 0;
    a.sparse = tinygltf::Accessor().sparse;
    a.normalized = scene.data[i].normalized;
    a.count = scene.data[i].count;
  }
  for (auto* list : {&m.extensionsUsed, &m.extensionsRequired}) {
    remove_extension(*list, "KHR_draco_mesh_compression");
    remove_extension(*list, "KHR_mesh_quantization");
  }
  dequantize(scene);
  check_primitives(scene);
  triangulate_strips_and_fans(scene);
  check_scene(scene, what_);
  return scene;
}

}  // namespace

Scene read_gltf(const std::filesystem::path& file, const ReadOptions& options) {
  GltfReader reader(file, options);
  return reader.read();
}

}  // namespace curvify
