// glTF reading, stages 3 and 4: tinygltf builds the document from the prepared JSON (with no
// access to the file system), then every buffer view and accessor is checked against what it
// reads before any data is copied, accessors are decoded into packed arrays (Draco through
// draco_codec.cpp), quantized attributes become float, primitives are checked (vertex counts,
// index values, finite positions), strips and fans become triangle lists, and images get
// their bytes.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "gltf_reader.h"

namespace curvify::io::gltf {

namespace {

// tinygltf file-system callbacks: tinygltf is given no buffers and no image files to load,
// so these refuse everything.
bool file_exists(const std::string&, void*) {
  return false;
}
std::string expand_file_path(const std::string& path, void*) {
  return path;
}
bool read_whole_file(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
  if (err) *err = "file access is disabled";
  return false;
}
bool write_whole_file(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}
bool load_image_data(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                     const unsigned char*, int, void*) {
  return true;  // image bytes are taken from their buffer views after validation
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

}  // namespace

// ---- 3. tinygltf builds the document --------------------------------------------------------

void GltfReader::load_document(const json& root, tinygltf::Model& model) {
  tinygltf::TinyGLTF loader;
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
  loader.SetImageLoader(&load_image_data, nullptr);
  loader.SetFsCallbacks(
      {&file_exists, &expand_file_path, &read_whole_file, &write_whole_file, this});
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
      fail(index_name("bufferViews", i), "byteOffset " + std::to_string(v.byteOffset) +
                                             " + byteLength " + std::to_string(v.byteLength) +
                                             " reads past " +
                                             index_name("buffers", std::size_t(v.buffer)) + " (" +
                                             std::to_string(size) + " bytes)");
  }
}

// Draco primitives whose accessors all have uncompressed fallback data use that data; the
// others are decoded from their Draco data, and their accessors are not read from buffers.
void GltfReader::select_draco_primitives(tinygltf::Model& m) {
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      auto& prim = m.meshes[mi].primitives[pi];
      auto it = prim.extensions.find("KHR_draco_mesh_compression");
      if (it == prim.extensions.end()) continue;
      std::vector<int> compressed;
      const auto& attributes = it->second.Get("attributes");
      if (attributes.IsObject())
        for (const auto& name : attributes.Keys())
          if (auto a = prim.attributes.find(name); a != prim.attributes.end())
            compressed.push_back(a->second);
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
}

void GltfReader::check_accessor(const tinygltf::Model& m, std::size_t i) const {
  const auto& a = m.accessors[i];
  const auto where = index_name("accessors", i);
  if (component_count(a.type) == 0)
    fail(where, "type " + std::to_string(a.type) + " is not an accessor type");
  if (component_size(a.componentType) == 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE ||
      a.componentType == TINYGLTF_COMPONENT_TYPE_INT)
    fail(where,
         "componentType " + std::to_string(a.componentType) + " is not a glTF component type");
  if (a.count == 0) fail(where, "count is 0 (an accessor holds at least one element)");
  if (draco_accessors_.count(i)) return;
  const std::uint64_t element = io::buffer_element_size(a.type, a.componentType);
  if (a.bufferView >= 0) {
    const auto& view = m.bufferViews[std::size_t(a.bufferView)];
    const std::uint64_t stride = view.byteStride ? view.byteStride : element;
    if (stride < element)
      fail(where, "byteStride " + std::to_string(stride) + " of " +
                      index_name("bufferViews", std::size_t(a.bufferView)) +
                      " is smaller than the element size " + std::to_string(element));
    std::uint64_t end = 0;
    if (!mul_add(stride, a.count - 1, element, end) || end + a.byteOffset < end ||
        end + a.byteOffset > view.byteLength) {
      fail(where,
           std::string(a.byteOffset ? "byteOffset " + std::to_string(a.byteOffset) + " + " : "") +
               "count " + std::to_string(a.count) + " x stride " + std::to_string(stride) +
               " reads past " + index_name("bufferViews", std::size_t(a.bufferView)) + " (" +
               std::to_string(view.byteLength) + " bytes)");
    }
  }
  if (a.sparse.isSparse) {
    const auto& s = a.sparse;
    const auto sw = where + ".sparse";
    if (s.count < 1 || std::uint64_t(s.count) > a.count)
      fail(sw, "count " + std::to_string(s.count) + " is not in 1..accessor count " +
                   std::to_string(a.count));
    const int isize = component_size(s.indices.componentType);
    if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(sw + ".indices", "componentType " + std::to_string(s.indices.componentType) +
                                " is not an unsigned integer type");
    auto check_range = [&](const std::string& part, int view_index, int offset,
                           std::uint64_t size) {
      const auto& view = m.bufferViews[std::size_t(view_index)];
      std::uint64_t end = 0;
      if (offset < 0 || !mul_add(std::uint64_t(s.count), size, std::uint64_t(offset), end) ||
          end > view.byteLength)
        fail(sw + "." + part, "byteOffset " + std::to_string(offset) + " + count " +
                                  std::to_string(s.count) + " x " + std::to_string(size) +
                                  " reads past " +
                                  index_name("bufferViews", std::size_t(view_index)) + " (" +
                                  std::to_string(view.byteLength) + " bytes)");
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
    const std::uint8_t* indices =
        view_data(m, s.indices.bufferView) + std::size_t(s.indices.byteOffset);
    const std::uint8_t* values =
        view_data(m, s.values.bufferView) + std::size_t(s.values.byteOffset);
    for (std::size_t k = 0; k < std::size_t(s.count); ++k) {
      std::uint32_t index = 0;
      switch (s.indices.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          index = indices[k];
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t v;
          std::memcpy(&v, indices + 2 * k, 2);
          index = v;
          break;
        }
        default:
          std::memcpy(&index, indices + 4 * k, 4);
          break;
      }
      if (index >= a.count)
        fail(index_name("accessors", i) + ".sparse.indices",
             "index " + std::to_string(index) + " (entry " + std::to_string(k) +
                 ") is not below count " + std::to_string(a.count));
      io::unpack_elements(values + k * element, element, 1, a.type, a.componentType,
                          d.bytes.data() + index * packed);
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
    if (!view_value.IsInt() || view_value.Get<int>() < 0 ||
        std::size_t(view_value.Get<int>()) >= m.bufferViews.size())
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
          fail(where, "attribute " + name + " (" + index_name("accessors", std::size_t(index)) +
                          ") has " + std::to_string(n) + " elements but " + first + " has " +
                          std::to_string(vertices));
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
                 name + " of " + where + ": element " +
                     std::to_string(k / std::size_t(d.components())) + " is not finite (" +
                     std::to_string(v) + ")");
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
            fail(where, "index " + std::to_string(v) + " (" + iw + ", element " +
                            std::to_string(k) + ") is not below the vertex count " +
                            std::to_string(vertices));
        }
      };
      if (idx.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) check_range(std::uint8_t{});
      if (idx.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
        check_range(std::uint16_t{});
      if (idx.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) check_range(std::uint32_t{});
    }
}

// Triangle strips and fans as lists (curvify::triangle_list, the spec's order).
void GltfReader::triangulate_strips_and_fans(Scene& scene) {
  auto& m = scene.document;
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      auto& prim = m.meshes[mi].primitives[pi];
      if (prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP && prim.mode != TINYGLTF_MODE_TRIANGLE_FAN)
        continue;
      std::vector<std::uint32_t> v;
      if (prim.indices >= 0) {
        v = scene.data[std::size_t(prim.indices)].to_indices();
      } else {
        v.resize(scene.data[std::size_t(prim.attributes.begin()->second)].count);
        for (std::size_t k = 0; k < v.size(); ++k) v[k] = std::uint32_t(k);
      }
      const std::vector<std::uint32_t> tris = triangle_list(prim.mode, v);
      if (tris.empty()) {
        warn(index_name("meshes", mi) + "." + index_name("primitives", pi) +
             ": strip or fan of fewer than 3 vertices");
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
      warn(index_name("images", i) +
           ": unknown image format (no mimeType, not PNG/JPEG/WebP/KTX2)");
    image.bufferView = -1;
    image.width = image.height = image.component = image.bits = image.pixel_type = -1;
    image.as_is = true;
  }
}

}  // namespace curvify::io::gltf
