// Writing a Scene as .glb or as .gltf + .bin + image files.
//
// Layout: one buffer; one bufferView per accessor, in accessor order, each starting on a
// 4-byte boundary, with `target` set for vertex attributes and indices; vertex elements
// whose size is not a multiple of 4 get a padded byteStride (glTF 2.0, 3.6.2.4); then the
// Draco blobs, then (for .glb) the images. Indices use UNSIGNED_SHORT when every value is
// below 65535, else UNSIGNED_INT (never UNSIGNED_BYTE: WebGPU and several engines cannot
// draw it, and the 2 bytes it saves per index rarely matter). Every accessor gets min/max.
//
// The JSON comes from tinygltf's serializer; we then add what it leaves out (the buffer,
// accessor extensions, sampler names, skin extras, ...) and put back the original text of
// every extras/extensions object that was not changed (see json_value.cpp). nlohmann's
// sorted objects and no timestamps make the output byte-identical for the same scene.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "io_internal.h"

namespace curvify {

namespace {

namespace fs = std::filesystem;
using io::index_name;
using nlohmann::json;

enum Usage : unsigned { kVertex = 1, kIndex = 2, kOther = 4 };

// The bytes of one bufferView: borrowed from the scene or owned.
struct ViewBytes {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::shared_ptr<std::vector<std::uint8_t>> owned;

  static ViewBytes borrow(std::span<const std::uint8_t> s) { return {s.data(), s.size(), nullptr}; }
  static ViewBytes own(std::vector<std::uint8_t> v) {
    auto p = std::make_shared<std::vector<std::uint8_t>>(std::move(v));
    return {p->data(), p->size(), p};
  }
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Per component, NaN skipped (a comparison with NaN is false); a column of NaN only gives no
// bounds. One pass with the bounds in registers: this runs over every vertex array written.
// N > 0: N components known at compile time; N = 0: `n` of them.
template <typename T, std::size_t N>
void min_max_columns(const std::uint8_t* p, std::size_t count, std::size_t n, T* lo, T* hi) {
  const std::size_t k = N > 0 ? N : n;
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t c = 0; c < k; ++c) {
      T v;
      std::memcpy(&v, p + (i * k + c) * sizeof(T), sizeof(T));
      if (v < lo[c]) lo[c] = v;
      if (v > hi[c]) hi[c] = v;
    }
}

template <typename T>
void min_max_of(const AccessorData& d, std::vector<double>& mn, std::vector<double>& mx) {
  const std::size_t n = std::size_t(d.components());
  mn.clear();
  mx.clear();
  if (n == 0 || n > 16 || d.count == 0) return;
  T lo[16], hi[16];
  for (std::size_t c = 0; c < n; ++c) {
    if constexpr (std::is_floating_point_v<T>)
      lo[c] = std::numeric_limits<T>::infinity(), hi[c] = -std::numeric_limits<T>::infinity();
    else
      lo[c] = std::numeric_limits<T>::max(), hi[c] = std::numeric_limits<T>::lowest();
  }
  const std::uint8_t* p = d.bytes.data();
  switch (n) {
    case 1:
      min_max_columns<T, 1>(p, d.count, n, lo, hi);
      break;
    case 2:
      min_max_columns<T, 2>(p, d.count, n, lo, hi);
      break;
    case 3:
      min_max_columns<T, 3>(p, d.count, n, lo, hi);
      break;
    case 4:
      min_max_columns<T, 4>(p, d.count, n, lo, hi);
      break;
    default:
      min_max_columns<T, 0>(p, d.count, n, lo, hi);
  }
  for (std::size_t c = 0; c < n; ++c) {
    // +-infinity values are bounds too: a column is empty only when nothing compared.
    const bool seen = lo[c] <= hi[c];
    if (!seen) {
      mn.clear();
      mx.clear();
      return;  // all-NaN column
    }
    mn.push_back(double(lo[c]));
    mx.push_back(double(hi[c]));
  }
}

void min_max(const AccessorData& d, std::vector<double>& mn, std::vector<double>& mx) {
  switch (d.component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      min_max_of<float>(d, mn, mx);
      break;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      min_max_of<std::int8_t>(d, mn, mx);
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      min_max_of<std::uint8_t>(d, mn, mx);
      break;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      min_max_of<std::int16_t>(d, mn, mx);
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      min_max_of<std::uint16_t>(d, mn, mx);
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      min_max_of<std::uint32_t>(d, mn, mx);
      break;
    default:
      mn.clear();
      mx.clear();
      break;
  }
}

// Index data as `component_type` (UNSIGNED_SHORT or UNSIGNED_INT).
std::vector<std::uint8_t> convert_indices(const AccessorData& d, int component_type) {
  const std::vector<std::uint32_t> v = d.to_indices();
  std::vector<std::uint8_t> out(v.size() * std::size_t(component_size(component_type)));
  if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto s = std::uint16_t(v[i]);
      std::memcpy(out.data() + 2 * i, &s, 2);
    }
  } else if (!v.empty()) {
    std::memcpy(out.data(), v.data(), 4 * v.size());
  }
  return out;
}

// A copy of the document without the image bytes (which may be large and are written
// straight from the scene).
tinygltf::Model copy_without_image_bytes(const tinygltf::Model& m) {
  tinygltf::Model out;
  out.accessors = m.accessors;
  out.animations = m.animations;
  out.materials = m.materials;
  out.meshes = m.meshes;
  out.nodes = m.nodes;
  out.textures = m.textures;
  out.skins = m.skins;
  out.samplers = m.samplers;
  out.cameras = m.cameras;
  out.scenes = m.scenes;
  out.lights = m.lights;
  out.defaultScene = m.defaultScene;
  out.extensionsUsed = m.extensionsUsed;
  out.extensionsRequired = m.extensionsRequired;
  out.asset = m.asset;
  out.extras = m.extras;
  out.extensions = m.extensions;
  out.extras_json_string = m.extras_json_string;
  out.extensions_json_string = m.extensions_json_string;
  out.images.reserve(m.images.size());
  for (const auto& image : m.images) {
    tinygltf::Image copy;
    copy.name = image.name;
    copy.uri = image.uri;
    copy.mimeType = image.mimeType;
    copy.extras = image.extras;
    copy.extensions = image.extensions;
    copy.extras_json_string = image.extras_json_string;
    copy.extensions_json_string = image.extensions_json_string;
    out.images.push_back(std::move(copy));
  }
  return out;
}

class GltfWriter {
 public:
  GltfWriter(const Scene& scene, const fs::path& file, const WriteOptions& options)
      : scene_(scene), file_(file), what_(file.string()), options_(options) {}

  void write();

 private:
  void warn(const std::string& message) const {
    if (options_.warn) options_.warn(what_ + ": " + message);
  }
  std::size_t add_view(ViewBytes bytes, int target, std::size_t stride);
  void analyse_usage();
  void compress_with_draco();
  void lay_out_accessors();
  void lay_out_images();
  json serialize();
  void write_bin_views(io::AtomicFile& out) const;

  const Scene& scene_;
  fs::path file_;
  std::string what_;
  const WriteOptions& options_;
  bool binary_ = false;

  tinygltf::Model out_;
  std::vector<unsigned> usage_;
  std::vector<int> references_;
  std::vector<bool> draco_owned_;  // original accessor written without data (Draco)
  std::vector<ViewBytes> views_;
  std::vector<std::size_t> view_offsets_;
  std::size_t bin_size_ = 0;
  std::vector<std::string> image_files_;  // .gltf: file name per image ("" = keep uri)
  bool used_draco_ = false;
};

std::size_t GltfWriter::add_view(ViewBytes bytes, int target, std::size_t stride) {
  const std::size_t offset = (bin_size_ + 3) & ~std::size_t(3);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes.size;
  view.byteStride = stride;
  view.target = target;
  out_.bufferViews.push_back(view);
  view_offsets_.push_back(offset);
  bin_size_ = offset + bytes.size;
  views_.push_back(std::move(bytes));
  return out_.bufferViews.size() - 1;
}

void GltfWriter::analyse_usage() {
  const auto& m = scene_.document;
  usage_.assign(m.accessors.size(), 0);
  references_.assign(m.accessors.size(), 0);
  auto use = [&](int a, unsigned how) {
    if (a < 0) return;
    usage_[std::size_t(a)] |= how;
    ++references_[std::size_t(a)];
  };
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      for (const auto& [name, a] : p.attributes) use(a, kVertex);
      for (const auto& t : p.targets)
        for (const auto& [name, a] : t) use(a, kVertex);
      use(p.indices, kIndex);
    }
  for (const auto& skin : m.skins) use(skin.inverseBindMatrices, kOther);
  for (const auto& anim : m.animations)
    for (const auto& s : anim.samplers) {
      use(s.input, kOther);
      use(s.output, kOther);
    }
  for (const auto& node : m.nodes)
    if (auto it = node.extensions.find("EXT_mesh_gpu_instancing"); it != node.extensions.end()) {
      const auto& attributes = it->second.Get("attributes");
      if (attributes.IsObject())
        for (const auto& key : attributes.Keys())
          if (attributes.Get(key).IsInt()) use(attributes.Get(key).Get<int>(), kOther);
    }
}

void GltfWriter::compress_with_draco() {
  const auto& m = scene_.document;
  draco_owned_.assign(m.accessors.size(), false);
  if (!options_.draco.enabled) return;
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const auto& p = m.meshes[mi].primitives[pi];
      const auto where = index_name("meshes", mi) + "." + index_name("primitives", pi);
      if (p.mode != TINYGLTF_MODE_TRIANGLES) continue;
      if (!p.targets.empty()) {
        warn(where + ": not Draco-compressed: morph targets need the original vertex order");
        continue;
      }
      std::vector<io::DracoAttributeInput> inputs;
      for (const auto& [name, a] : p.attributes)
        inputs.push_back({name, &scene_.data[std::size_t(a)]});
      std::vector<std::uint32_t> indices;
      if (p.indices >= 0) {
        indices = scene_.data[std::size_t(p.indices)].to_indices();
      } else if (!inputs.empty()) {
        indices.resize(inputs[0].data->count);
        for (std::size_t k = 0; k < indices.size(); ++k) indices[k] = std::uint32_t(k);
      }
      io::DracoEncoded encoded;
      if (!io::encode_draco_primitive(inputs, indices, options_.draco, encoded, options_,
                                      what_ + ": " + where))
        continue;
      used_draco_ = true;
      auto& prim = out_.meshes[mi].primitives[pi];
      // Each compressed primitive needs accessors of its own (Draco reorders vertices);
      // an accessor used only here becomes one, others are duplicated.
      auto own_accessor = [&](int original) -> int {
        if (original >= 0 && references_[std::size_t(original)] == 1) {
          draco_owned_[std::size_t(original)] = true;
          return original;
        }
        tinygltf::Accessor copy =
            original >= 0 ? m.accessors[std::size_t(original)] : tinygltf::Accessor();
        copy.bufferView = -1;
        out_.accessors.push_back(copy);
        return int(out_.accessors.size() - 1);
      };
      tinygltf::Value::Object ids;
      std::size_t k = 0;
      for (auto& [name, a] : prim.attributes) {
        const int index = own_accessor(a);
        auto& acc = out_.accessors[std::size_t(index)];
        const AccessorData& d = encoded.decoded[k];
        acc.bufferView = -1;
        acc.byteOffset = 0;
        acc.count = d.count;
        acc.componentType = d.component_type;
        acc.type = d.type;
        acc.normalized = d.normalized;
        acc.sparse = tinygltf::Accessor().sparse;
        min_max(d, acc.minValues, acc.maxValues);
        a = index;
        ids[name] = tinygltf::Value(encoded.attribute_ids[k]);
        ++k;
      }
      const int index = own_accessor(p.indices);
      auto& acc = out_.accessors[std::size_t(index)];
      acc.bufferView = -1;
      acc.byteOffset = 0;
      acc.type = TINYGLTF_TYPE_SCALAR;
      acc.normalized = false;
      acc.count = encoded.decoded_index_count;
      acc.componentType = encoded.decoded_max_index < 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                                                            : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      acc.sparse = tinygltf::Accessor().sparse;
      acc.minValues = {double(encoded.decoded_min_index)};
      acc.maxValues = {double(encoded.decoded_max_index)};
      prim.indices = index;
      const std::size_t view = add_view(ViewBytes::own(std::move(encoded.bytes)), 0, 0);
      tinygltf::Value::Object ext;
      ext["bufferView"] = tinygltf::Value(int(view));
      ext["attributes"] = tinygltf::Value(std::move(ids));
      prim.extensions["KHR_draco_mesh_compression"] = tinygltf::Value(std::move(ext));
    }
}

void GltfWriter::lay_out_accessors() {
  const auto& m = scene_.document;
  for (std::size_t i = 0; i < m.accessors.size(); ++i) {
    if (draco_owned_[i]) continue;
    const AccessorData& d = scene_.data[i];
    auto& acc = out_.accessors[i];
    if (d.count == 0)
      throw Error(what_ + ": " + index_name("accessors", i) +
                  ": count is 0 (glTF needs at least one element)");
    acc.byteOffset = 0;
    acc.sparse = tinygltf::Accessor().sparse;
    acc.componentType = d.component_type;
    acc.type = d.type;
    acc.normalized = d.normalized;
    acc.count = d.count;
    const unsigned how = usage_[i];
    if (how == kIndex && d.type == TINYGLTF_TYPE_SCALAR && !d.normalized &&
        (d.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
         d.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
         d.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
      min_max(d, acc.minValues, acc.maxValues);
      const double max = acc.maxValues.empty() ? 0 : acc.maxValues[0];
      const int type = max < 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                                   : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      if (max >= 4294967295.0)
        throw Error(what_ + ": " + index_name("accessors", i) +
                    ": index 4294967295 is reserved (primitive restart)");
      acc.componentType = type;
      ViewBytes bytes = type == d.component_type ? ViewBytes::borrow(d.bytes)
                                                 : ViewBytes::own(convert_indices(d, type));
      acc.bufferView = int(add_view(std::move(bytes), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, 0));
      continue;
    }
    min_max(d, acc.minValues, acc.maxValues);
    const std::size_t packed = d.element_size();
    std::size_t element = io::buffer_element_size(d.type, d.component_type);
    int target = 0;
    std::size_t stride = 0;
    if (how == kVertex) {
      target = TINYGLTF_TARGET_ARRAY_BUFFER;
      if (element % 4 != 0) {
        element = (element + 3) & ~std::size_t(3);
        stride = element;
      }
    }
    ViewBytes bytes;
    if (element == packed) {
      bytes = ViewBytes::borrow(d.bytes);
    } else {
      std::vector<std::uint8_t> laid(d.count * element);
      io::pack_elements(d.bytes.data(), d.count, d.type, d.component_type, element, laid.data());
      bytes = ViewBytes::own(std::move(laid));
    }
    acc.bufferView = int(add_view(std::move(bytes), target, stride));
  }
}

// .gltf: each image is written as "<output stem>_<index>.<ext>" beside the output, so that
// every file a write creates is named after its output: two outputs with different names never
// write the same file, and a tool can tell in advance which names an output may take
// (docs/io.md). The extension follows the MIME type and is never .bin, .gltf or .glb.
void GltfWriter::lay_out_images() {
  const auto& m = scene_.document;
  image_files_.assign(m.images.size(), "");
  for (std::size_t i = 0; i < m.images.size(); ++i) {
    const auto& image = m.images[i];
    auto& out = out_.images[i];
    const auto where = index_name("images", i);
    std::string mime = image.mimeType;
    if (mime.empty()) mime = io::sniff_image_mime_type(image.image);
    if (image.image.empty()) {
      if (image.uri.empty()) throw Error(what_ + ": " + where + ": has neither bytes nor a uri");
      warn(where + ": no image bytes (the file was missing); uri '" + image.uri +
           "' written as it was");
      out.uri = image.uri;
      out.bufferView = -1;
      continue;
    }
    if (binary_) {
      if (mime.empty()) {
        mime = "application/octet-stream";
        warn(where + ": unknown image format; mimeType " + mime);
      }
      out.uri.clear();
      out.mimeType = mime;
      out.bufferView = int(add_view(ViewBytes::borrow(image.image), 0, 0));
      continue;
    }
    std::string ext = io::extension_for_mime_type(mime);
    if (ext == "bin") ext = "dat";  // unknown type: not the name of another output's .bin
    const std::string name = file_.stem().string() + "_" + std::to_string(i) + "." + ext;
    image_files_[i] = name;
    out.uri = io::encode_uri_file_name(name);
    out.bufferView = -1;
    out.mimeType = mime;
  }
}

json GltfWriter::serialize() {
  tinygltf::TinyGLTF serializer;
  serializer.SetImageWriter(
      [](const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*,
         void*) {
        return false;  // images are written by us; tinygltf keeps the uri we set
      },
      nullptr);
  // tinygltf 2.7 writes min/max of integer accessors through static_cast<int>, undefined
  // for UNSIGNED_INT values from 2^31 up: it gets none, and the exact values are put in below.
  std::vector<std::pair<std::vector<double>, std::vector<double>>> integer_min_max(
      out_.accessors.size());
  for (std::size_t i = 0; i < out_.accessors.size(); ++i) {
    auto& a = out_.accessors[i];
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) continue;
    integer_min_max[i] = {std::move(a.minValues), std::move(a.maxValues)};
    a.minValues.clear();
    a.maxValues.clear();
  }
  std::ostringstream text;
  serializer.WriteGltfSceneToStream(&out_, text, false, false);
  json j = json::parse(text.str());
  for (std::size_t i = 0; i < integer_min_max.size(); ++i) {
    auto& [mn, mx] = integer_min_max[i];
    if (mn.empty() || !j.contains("accessors") || i >= j["accessors"].size()) continue;
    auto as_integers = [](const std::vector<double>& v) {
      json out = json::array();
      for (const double x : v) out.push_back(std::int64_t(x));  // exact: 8- to 32-bit values
      return out;
    };
    j["accessors"][i]["min"] = as_integers(mn);
    j["accessors"][i]["max"] = as_integers(mx);
    out_.accessors[i].minValues = std::move(mn);
    out_.accessors[i].maxValues = std::move(mx);
  }

  if (bin_size_ > 0) {
    json buffer = {{"byteLength", bin_size_}};
    if (!binary_) buffer["uri"] = io::encode_uri_file_name(file_.stem().string() + ".bin");
    j["buffers"] = json::array({buffer});
  }
  const auto& m = out_;
  auto put = [](json& o, const auto& x) {
    io::put_extras_and_extensions(o, x.extras, x.extras_json_string, x.extensions,
                                  x.extensions_json_string);
  };
  auto each = [&](const char* key, const auto& list, auto&& f) {
    if (list.empty() || !j.contains(key)) return;
    for (std::size_t i = 0; i < list.size() && i < j[key].size(); ++i) f(j[key][i], list[i]);
  };
  each("accessors", m.accessors, [&](json& o, const tinygltf::Accessor& a) { put(o, a); });
  each("animations", m.animations, [&](json& o, const tinygltf::Animation& a) {
    put(o, a);
    for (std::size_t k = 0; k < a.channels.size(); ++k) {
      json& c = o["channels"][k];
      put(c, a.channels[k]);
      // tinygltf writes node -1 for a target without a node (one an extension defines).
      if (a.channels[k].target_node < 0) c["target"].erase("node");
      io::put_extras_and_extensions(c["target"], tinygltf::Value(), "",
                                    a.channels[k].target_extensions,
                                    a.channels[k].target_extensions_json_string);
    }
    for (std::size_t k = 0; k < a.samplers.size(); ++k) put(o["samplers"][k], a.samplers[k]);
  });
  put(j["asset"], m.asset);
  if (!m.asset.minVersion.empty()) j["asset"]["minVersion"] = m.asset.minVersion;
  each("cameras", m.cameras, [&](json& o, const tinygltf::Camera& c) {
    put(o, c);
    if (o.contains("perspective")) {
      put(o["perspective"], c.perspective);
      // tinygltf reads a missing zfar (an infinite projection) as 0 and writes it back as 0,
      // which glTF forbids (zfar > znear): leave it out again.
      if (!(c.perspective.zfar > 0)) o["perspective"].erase("zfar");
    }
    if (o.contains("orthographic")) put(o["orthographic"], c.orthographic);
  });
  each("images", m.images, [&](json& o, const tinygltf::Image& x) { put(o, x); });
  each("materials", m.materials, [&](json& o, const tinygltf::Material& x) {
    put(o, x);
    auto sub = [&](const char* key, const auto& info, bool present) {
      if (present) put(o[key], info);
    };
    const auto& pbr = x.pbrMetallicRoughness;
    if (o.contains("pbrMetallicRoughness") || pbr.extras.Type() != tinygltf::NULL_TYPE ||
        !pbr.extensions.empty() || !pbr.extras_json_string.empty()) {
      json& po = o["pbrMetallicRoughness"];
      put(po, pbr);
      if (pbr.baseColorTexture.index >= 0) put(po["baseColorTexture"], pbr.baseColorTexture);
      if (pbr.metallicRoughnessTexture.index >= 0)
        put(po["metallicRoughnessTexture"], pbr.metallicRoughnessTexture);
      if (po.empty()) o.erase("pbrMetallicRoughness");
    }
    sub("normalTexture", x.normalTexture, x.normalTexture.index >= 0);
    sub("occlusionTexture", x.occlusionTexture, x.occlusionTexture.index >= 0);
    sub("emissiveTexture", x.emissiveTexture, x.emissiveTexture.index >= 0);
  });
  each("meshes", m.meshes, [&](json& o, const tinygltf::Mesh& x) {
    put(o, x);
    for (std::size_t k = 0; k < x.primitives.size(); ++k) put(o["primitives"][k], x.primitives[k]);
  });
  each("nodes", m.nodes, [&](json& o, const tinygltf::Node& x) { put(o, x); });
  each("samplers", m.samplers, [&](json& o, const tinygltf::Sampler& x) {
    put(o, x);
    if (!x.name.empty()) o["name"] = x.name;
  });
  each("scenes", m.scenes, [&](json& o, const tinygltf::Scene& x) { put(o, x); });
  each("skins", m.skins, [&](json& o, const tinygltf::Skin& x) { put(o, x); });
  each("textures", m.textures, [&](json& o, const tinygltf::Texture& x) { put(o, x); });

  // Root: tinygltf writes KHR_lights_punctual from document.lights; keep that one.
  json lights;
  if (!m.lights.empty() && j.contains("extensions") &&
      j["extensions"].contains("KHR_lights_punctual"))
    lights = j["extensions"]["KHR_lights_punctual"];
  put(j, m);  // KHR_lights_punctual verbatim here if its value is unchanged
  if (!lights.is_null()) {
    for (std::size_t k = 0; k < m.lights.size() && k < lights["lights"].size(); ++k) {
      json& lo = lights["lights"][k];
      put(lo, m.lights[k]);
      if (lo.contains("spot")) put(lo["spot"], m.lights[k].spot);
    }
    // The lights as read, unless they changed (nlohmann compares 1 and 1.0 as equal).
    json& current = j["extensions"]["KHR_lights_punctual"];
    if (!(current == lights)) current = std::move(lights);
  }
  return j;
}

void GltfWriter::write_bin_views(io::AtomicFile& out) const {
  std::size_t at = 0;
  for (std::size_t k = 0; k < views_.size(); ++k) {
    out.write_zeros(view_offsets_[k] - at);
    out.write({views_[k].data, views_[k].size});
    at = view_offsets_[k] + views_[k].size;
  }
}

void GltfWriter::write() {
  const std::string ext = lower(file_.extension().string());
  if (ext != ".glb" && ext != ".gltf")
    throw Error(what_ + ": cannot write '" + ext + "' files (use .glb or .gltf)");
  binary_ = ext == ".glb";
  check_scene(scene_, what_);

  out_ = copy_without_image_bytes(scene_.document);
  analyse_usage();
  compress_with_draco();
  lay_out_accessors();
  lay_out_images();
  for (auto* list : {&out_.extensionsUsed, &out_.extensionsRequired})
    list->erase(std::remove(list->begin(), list->end(), "KHR_draco_mesh_compression"), list->end());
  if (used_draco_) {
    out_.extensionsUsed.push_back("KHR_draco_mesh_compression");
    out_.extensionsRequired.push_back("KHR_draco_mesh_compression");
  }

  json j;
  try {
    j = serialize();
  } catch (const json::exception& e) {
    // tinygltf's serializer refuses strings that are not UTF-8 (the readers never make any).
    std::string why = e.what();
    if (auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);
    throw Error(what_ + ": cannot write the document: " + io::printable(why, 400));
  }
  std::string text =
      binary_ ? j.dump(-1, ' ', false, json::error_handler_t::replace)
              : j.dump(options_.pretty_json ? 2 : -1, ' ', false, json::error_handler_t::replace);

  if (binary_) {
    const std::size_t json_padded = (text.size() + 3) & ~std::size_t(3);
    const std::size_t bin_padded = (bin_size_ + 3) & ~std::size_t(3);
    const std::uint64_t total =
        12 + 8 + std::uint64_t(json_padded) + (bin_size_ ? 8 + std::uint64_t(bin_padded) : 0);
    if (total > std::numeric_limits<std::uint32_t>::max())
      throw Error(what_ + ": " + std::to_string(total) +
                  " bytes are too many for a .glb (4 GiB); write .gltf");
    auto u32 = [](std::uint32_t v) {
      std::array<std::uint8_t, 4> b{std::uint8_t(v), std::uint8_t(v >> 8), std::uint8_t(v >> 16),
                                    std::uint8_t(v >> 24)};
      return b;
    };
    io::AtomicFile out(file_);
    out.write(u32(0x46546C67));
    out.write(u32(2));
    out.write(u32(std::uint32_t(total)));
    out.write(u32(std::uint32_t(json_padded)));
    out.write(u32(0x4E4F534A));
    out.write(text);
    out.write(std::string(json_padded - text.size(), ' '));
    if (bin_size_) {
      out.write(u32(std::uint32_t(bin_padded)));
      out.write(u32(0x004E4942));
      write_bin_views(out);
      out.write_zeros(bin_padded - bin_size_);
    }
    out.commit();
    return;
  }

  // .gltf: the companions first, so that the .gltf never names a file not yet there.
  const fs::path folder = file_.parent_path();
  if (bin_size_) {
    io::AtomicFile bin(folder / (file_.stem().string() + ".bin"));
    write_bin_views(bin);
    bin.commit();
  }
  for (std::size_t i = 0; i < image_files_.size(); ++i)
    if (!image_files_[i].empty())
      write_file_atomically(folder / image_files_[i], scene_.document.images[i].image);
  text.push_back('\n');
  io::AtomicFile out(file_);
  out.write(text);
  out.commit();
}

}  // namespace

void write_scene(const Scene& scene, const std::filesystem::path& file,
                 const WriteOptions& options) {
  GltfWriter writer(scene, file, options);
  writer.write();
}

}  // namespace curvify
