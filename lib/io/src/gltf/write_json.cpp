// glTF writing, the JSON: tinygltf's serializer writes the document, then what it leaves out
// or gets wrong is put in (the buffer, exact integer min/max, sampler names, ...) and the
// original text of every unchanged extras/extensions object is put back (json_value.cpp).
#include <sstream>

#include "gltf_writer.h"

namespace curvify::io::gltf {

namespace {

// Sets o's extras and extensions from x's (tinygltf leaves most of them out).
template <typename T>
void put(json& o, const T& x) {
  io::put_extras_and_extensions(o, x.extras, x.extras_json_string, x.extensions,
                                x.extensions_json_string);
}

// f(j[key][i], list[i]) for every object of the document's array `key`.
template <typename List, typename F>
void each(json& j, const char* key, const List& list, F&& f) {
  if (list.empty() || !j.contains(key)) return;
  for (std::size_t i = 0; i < list.size() && i < j[key].size(); ++i) f(j[key][i], list[i]);
}

}  // namespace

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
  if (fallback_size_ > 0) {
    j["buffers"].push_back({{"byteLength", fallback_size_},
                            {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    for (std::size_t k = 0; k < meshopt_views_.size(); ++k)
      if (!meshopt_views_[k].is_null())
        j["bufferViews"][k]["extensions"]["EXT_meshopt_compression"] = meshopt_views_[k];
  }
  put_back_object_extras(j);
  put_back_material_extras(j);
  put_back_root_extras(j);
  return j;
}

void GltfWriter::put_back_object_extras(json& j) const {
  const auto& m = out_;
  each(j, "accessors", m.accessors, [&](json& o, const tinygltf::Accessor& a) { put(o, a); });
  each(j, "animations", m.animations, [&](json& o, const tinygltf::Animation& a) {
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
  each(j, "cameras", m.cameras, [&](json& o, const tinygltf::Camera& c) {
    put(o, c);
    if (o.contains("perspective")) {
      put(o["perspective"], c.perspective);
      // tinygltf reads a missing zfar (an infinite projection) as 0 and writes it back as 0,
      // which glTF forbids (zfar > znear): leave it out again.
      if (!(c.perspective.zfar > 0)) o["perspective"].erase("zfar");
    }
    if (o.contains("orthographic")) put(o["orthographic"], c.orthographic);
  });
  each(j, "images", m.images, [&](json& o, const tinygltf::Image& x) { put(o, x); });
  each(j, "meshes", m.meshes, [&](json& o, const tinygltf::Mesh& x) {
    put(o, x);
    for (std::size_t k = 0; k < x.primitives.size(); ++k) put(o["primitives"][k], x.primitives[k]);
  });
  each(j, "nodes", m.nodes, [&](json& o, const tinygltf::Node& x) { put(o, x); });
  each(j, "samplers", m.samplers, [&](json& o, const tinygltf::Sampler& x) {
    put(o, x);
    if (!x.name.empty()) o["name"] = x.name;
  });
  each(j, "scenes", m.scenes, [&](json& o, const tinygltf::Scene& x) { put(o, x); });
  each(j, "skins", m.skins, [&](json& o, const tinygltf::Skin& x) { put(o, x); });
  each(j, "textures", m.textures, [&](json& o, const tinygltf::Texture& x) { put(o, x); });
}

void GltfWriter::put_back_material_extras(json& j) const {
  each(j, "materials", out_.materials, [&](json& o, const tinygltf::Material& x) {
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
}

void GltfWriter::put_back_root_extras(json& j) const {
  const auto& m = out_;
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
}

}  // namespace curvify::io::gltf
