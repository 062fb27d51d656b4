// glTF writing, the buffer: which accessors are vertex data, indices or other data, one
// bufferView per accessor (gltf_writer.h describes the layout), and where the images go.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "gltf_writer.h"

namespace curvify::io::gltf {

namespace {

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

}  // namespace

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

}  // namespace curvify::io::gltf
