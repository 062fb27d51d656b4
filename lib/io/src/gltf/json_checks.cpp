// glTF reading, stage 2: checks and preparation on the parsed JSON, before tinygltf sees it.
// Every integer that indexes an array or sizes a read is checked (tinygltf would truncate it
// silently); buffers are matched with their bytes (the GLB's BIN chunk, a mapped file or a
// data: URI) and buffer views with their buffers; images are loaded by us and handed to
// tinygltf as tokens; indices without a buffer view are hidden from tinygltf.
#include <algorithm>
#include <cmath>
#include <limits>

#include "gltf_reader.h"

namespace curvify::io::gltf {

namespace {

constexpr std::uint64_t kMaxJsonInteger = std::uint64_t(1) << 53;

}  // namespace

void GltfReader::check_version(const json& root) const {
  if (!root.contains("asset") || !root["asset"].is_object() || !root["asset"].contains("version") ||
      !root["asset"]["version"].is_string())
    fail("asset", "missing or without a version string (not a glTF 2.0 file?)");
  const std::string version = root["asset"]["version"];
  if (version.rfind("2.", 0) != 0) fail("asset.version", "'" + version + "' is not glTF 2.x");
}

// The integer-valued properties that index arrays or size reads: they must be non-negative
// integers that fit in an int (tinygltf stores them as int and would truncate silently).
void GltfReader::check_integers(const json& root) const {
  check_buffer_integers(root);
  check_mesh_integers(root);
  check_node_integers(root);
  check_animation_integers(root);
  const json& textures = root_array(root, "textures");
  for (std::size_t i = 0; i < textures.size(); ++i) {
    check_index(textures[i], "source", index_name("textures", i), false);
    check_index(textures[i], "sampler", index_name("textures", i), false);
  }
  const json& images = root_array(root, "images");
  for (std::size_t i = 0; i < images.size(); ++i)
    check_index(images[i], "bufferView", index_name("images", i), false);
  const json& scenes = root_array(root, "scenes");
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (!scenes[i].is_object()) fail(index_name("scenes", i), "is not a JSON object");
    check_index_array(scenes[i], "nodes", index_name("scenes", i));
  }
  if (root.contains("scene")) check_index(root, "scene", "document", false);
}

// An index property: a non-negative integer that fits in an int.
void GltfReader::check_index(const json& obj, const char* key, const std::string& where,
                             bool required) const {
  if (!obj.is_object()) fail(where, "is not a JSON object");
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) fail(where, std::string("required property '") + key + "' is missing");
    return;
  }
  const json& v = *it;
  const bool integral = v.is_number_unsigned() ||
                        (v.is_number_integer() && v.get<std::int64_t>() >= 0) ||
                        (v.is_number_float() && v.get<double>() >= 0 &&
                         v.get<double>() == std::floor(v.get<double>()));
  double value = v.is_number() ? v.get<double>() : -1;
  if (!integral || value > double(std::numeric_limits<int>::max()))
    fail(where + "." + key, v.dump() + " is not a non-negative integer");
}

// A byte size or offset: a non-negative integer that a double holds exactly (below 2^53).
void GltfReader::check_size(const json& obj, const char* key, const std::string& where,
                            bool required) const {
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) fail(where, std::string("required property '") + key + "' is missing");
    return;
  }
  const json& v = *it;
  const bool ok = v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0) ||
                  (v.is_number_float() && v.get<double>() >= 0 &&
                   v.get<double>() == std::floor(v.get<double>()) &&
                   v.get<double>() <= double(kMaxJsonInteger));
  if (!ok) fail(where + "." + key, v.dump() + " is not a non-negative integer");
}

// An array of indices (a node's children, a skin's joints, a scene's nodes), when present.
void GltfReader::check_index_array(const json& obj, const char* key,
                                   const std::string& where) const {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!it->is_array()) fail(where + "." + key, "is not an array");
  for (std::size_t k = 0; k < it->size(); ++k) {
    json holder = {{"v", (*it)[k]}};
    check_index(holder, "v", where + "." + key + "[" + std::to_string(k) + "]", true);
  }
}

// The root's array `name`; an empty one when absent.
const json& GltfReader::root_array(const json& root, const char* name) const {
  static const json empty = json::array();
  auto it = root.find(name);
  if (it == root.end()) return empty;
  if (!it->is_array()) fail(name, "is not an array");
  return *it;
}

void GltfReader::check_buffer_integers(const json& root) const {
  const json& buffers = root_array(root, "buffers");
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const auto where = index_name("buffers", i);
    if (!buffers[i].is_object()) fail(where, "is not a JSON object");
    check_size(buffers[i], "byteLength", where, true);
  }
  const json& views = root_array(root, "bufferViews");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto where = index_name("bufferViews", i);
    check_index(views[i], "buffer", where, true);
    check_size(views[i], "byteOffset", where, false);
    check_size(views[i], "byteLength", where, true);
    check_index(views[i], "byteStride", where, false);
  }
  const json& accessors = root_array(root, "accessors");
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const auto where = index_name("accessors", i);
    const json& a = accessors[i];
    check_index(a, "bufferView", where, false);
    check_size(a, "byteOffset", where, false);
    check_index(a, "componentType", where, true);
    check_size(a, "count", where, true);
    if (!a.contains("type") || !a["type"].is_string())
      fail(where, "required property 'type' is missing or not a string");
    if (auto s = a.find("sparse"); s != a.end()) {
      check_index(*s, "count", where + ".sparse", true);
      if (!s->contains("indices") || !s->contains("values"))
        fail(where + ".sparse", "needs 'indices' and 'values'");
      check_index((*s)["indices"], "bufferView", where + ".sparse.indices", true);
      check_index((*s)["indices"], "byteOffset", where + ".sparse.indices", false);
      check_index((*s)["indices"], "componentType", where + ".sparse.indices", true);
      check_index((*s)["values"], "bufferView", where + ".sparse.values", true);
      check_index((*s)["values"], "byteOffset", where + ".sparse.values", false);
    }
  }
}

void GltfReader::check_mesh_integers(const json& root) const {
  const json& meshes = root_array(root, "meshes");
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const auto where = index_name("meshes", i);
    if (!meshes[i].is_object() || !meshes[i].contains("primitives") ||
        !meshes[i]["primitives"].is_array())
      fail(where, "has no 'primitives' array");
    const json& prims = meshes[i]["primitives"];
    for (std::size_t j = 0; j < prims.size(); ++j) {
      const auto pw = where + "." + index_name("primitives", j);
      check_index(prims[j], "indices", pw, false);
      check_index(prims[j], "material", pw, false);
      check_index(prims[j], "mode", pw, false);
      if (!prims[j].contains("attributes") || !prims[j]["attributes"].is_object())
        fail(pw, "has no 'attributes' object");
      for (auto it = prims[j]["attributes"].begin(); it != prims[j]["attributes"].end(); ++it)
        check_index(prims[j]["attributes"], it.key().c_str(), pw + ".attributes", true);
      if (auto t = prims[j].find("targets"); t != prims[j].end() && t->is_array())
        for (std::size_t k = 0; k < t->size(); ++k)
          if ((*t)[k].is_object())
            for (auto it = (*t)[k].begin(); it != (*t)[k].end(); ++it)
              check_index((*t)[k], it.key().c_str(), pw + "." + index_name("targets", k), true);
    }
  }
}

void GltfReader::check_node_integers(const json& root) const {
  const json& nodes = root_array(root, "nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto where = index_name("nodes", i);
    for (const char* key : {"mesh", "skin", "camera"}) check_index(nodes[i], key, where, false);
    check_index_array(nodes[i], "children", where);
  }
  const json& skins = root_array(root, "skins");
  for (std::size_t i = 0; i < skins.size(); ++i) {
    const auto where = index_name("skins", i);
    check_index(skins[i], "inverseBindMatrices", where, false);
    check_index(skins[i], "skeleton", where, false);
    check_index_array(skins[i], "joints", where);
  }
}

void GltfReader::check_animation_integers(const json& root) const {
  const json& animations = root_array(root, "animations");
  for (std::size_t i = 0; i < animations.size(); ++i) {
    const auto where = index_name("animations", i);
    if (!animations[i].is_object()) fail(where, "is not a JSON object");
    if (auto s = animations[i].find("samplers"); s != animations[i].end() && s->is_array())
      for (std::size_t j = 0; j < s->size(); ++j) {
        check_index((*s)[j], "input", where + "." + index_name("samplers", j), true);
        check_index((*s)[j], "output", where + "." + index_name("samplers", j), true);
      }
    if (auto c = animations[i].find("channels"); c != animations[i].end() && c->is_array())
      for (std::size_t j = 0; j < c->size(); ++j) {
        const auto cw = where + "." + index_name("channels", j);
        check_index((*c)[j], "sampler", cw, true);
        // tinygltf keeps a channel without a target (it animates nothing and is written back
        // invalid) and drops one whose target has no node: refuse the first, say the second.
        auto t = (*c)[j].find("target");
        if (t == (*c)[j].end() || !t->is_object())
          fail(cw, "required property 'target' is missing or not an object");
        if (!t->contains("path") || !(*t)["path"].is_string())
          fail(cw + ".target", "required property 'path' is missing or not a string");
        check_index(*t, "node", cw + ".target", false);
        if (!t->contains("node"))
          warn(cw +
               ".target: no node (a target that an extension defines is not supported); channel "
               "dropped");
      }
  }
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
      fail_over_budget(where, "byteLength " + std::to_string(length) + " exceeds the limit of " +
                                  std::to_string(options_.max_bytes));
    lengths.push_back(length);
    std::span<const std::uint8_t> bytes;
    if (is_meshopt_fallback(b)) {
      fallback_buffers_.insert(i);  // not read: its views are decoded (meshopt_views.cpp)
    } else if (!b.contains("uri")) {
      if (!glb_ || i != 0) fail(where, "has no uri (only the first buffer of a .glb may lack one)");
      if (!has_bin_) fail(where, "refers to the GLB's BIN chunk, but the file has none");
      if (length > bin_length_)
        fail(where, "byteLength " + std::to_string(length) +
                        " is larger than the GLB's BIN chunk (" + std::to_string(bin_length_) +
                        " bytes)");
      if (bin_length_ - length > 3)
        warn(where + ": BIN chunk is " + std::to_string(bin_length_ - length) +
             " bytes longer than byteLength");
      bytes = file_map_.bytes().subspan(std::size_t(bin_offset_), std::size_t(length));
    } else {
      if (!b["uri"].is_string()) fail(where + ".uri", "is not a string");
      const std::string uri = b["uri"].get<std::string>();
      if (io::is_data_uri(uri)) {
        std::string mime;
        owned_.push_back(io::decode_data_uri(uri, mime, what_ + ": " + where));
        bytes = owned_.back();
      } else {
        const fs::path path =
            io::resolve_uri(uri, folder_, options_.allow_external_uris, what_ + ": " + where);
        const std::uint64_t budget =
            options_.max_bytes - std::min(options_.max_bytes, external_bytes_);
        mappings_.emplace_back(path, budget,
                               what_ + ": " + where + ": uri '" + io::printable(uri) + "'");
        bytes = mappings_.back().bytes();
      }
      if (bytes.size() < length)
        fail(where, "uri holds " + std::to_string(bytes.size()) + " bytes but byteLength is " +
                        std::to_string(length));
      if (bytes.size() > length) {
        if (bytes.size() - length > 3)
          warn(where + ": data is " + std::to_string(bytes.size() - length) +
               " bytes longer than byteLength; ignored");
        bytes = bytes.first(std::size_t(length));
      }
    }
    if (b.contains("uri") && !fallback_buffers_.count(i)) charge_external(length, where);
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
      fail(where, "byteOffset " + std::to_string(offset) + " + byteLength " +
                      std::to_string(length) + " reads past " + index_name("buffers", buffer) +
                      " (" + std::to_string(lengths[buffer]) + " bytes)");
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
    if (image.contains("mimeType") && image["mimeType"].is_string())
      src.mime_type = image["mimeType"];
    if (has_view) {
      if (image["bufferView"].get<std::uint64_t>() >= view_count)
        fail(where, "bufferView refers to bufferViews[" + image["bufferView"].dump() +
                        "] but there are " + std::to_string(view_count) + " bufferViews");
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
      const fs::path path = io::resolve_uri(src.original_uri, folder_, options_.allow_external_uris,
                                            what_ + ": " + where);
      std::error_code ec;
      if (!fs::exists(path, ec)) {
        src.missing = true;
        warn(where + ": uri '" + io::printable(src.original_uri) +
             "': file not found; kept as a reference");
      } else {
        const std::uint64_t budget =
            options_.max_bytes - std::min(options_.max_bytes, external_bytes_);
        src.bytes = io::read_file(
            path, budget, what_ + ": " + where + ": uri '" + io::printable(src.original_uri) + "'");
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
      const bool viewed = accessors && index < accessors->size() &&
                          (*accessors)[index].contains("bufferView") &&
                          (*accessors)[index]["bufferView"].get<std::uint64_t>() < views;
      if (viewed) continue;
      detached_indices_.push_back({{i, j}, int(index)});
      prims[j].erase("indices");
    }
  }
}

}  // namespace curvify::io::gltf
