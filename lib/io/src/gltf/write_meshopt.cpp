// glTF writing, meshopt (WriteOptions::meshopt): after the buffer is laid out, each bufferView
// of accessor data is compressed with EXT_meshopt_compression where it can be and where that
// makes the file smaller. Lossless by design, so that what is written reads back exactly and passes
// curvify-inspect (docs/format.md): vertex and other data go through the vertex codec
// (ATTRIBUTES, no filters: the 4D attributes stay exact floats), indices through the index
// codec (TRIANGLES for triangle lists, which may rotate a triangle's vertices but keeps its
// winding; INDICES for others). Elements that are not a multiple of 4 bytes (byte or short
// scalars outside vertex data) stay uncompressed. The compressed bytes take the views' places
// in buffers[0]; the views index a fallback buffer (buffers[1]) that holds no data, so the
// extension is required. meshoptimizer's encoders are deterministic.
#include <meshoptimizer.h>

#include <cstring>

#include "gltf_writer.h"

namespace curvify::io::gltf {

void GltfWriter::compress_with_meshopt() {
  meshopt_views_.assign(out_.bufferViews.size(), json());
  if (!options_.meshopt.enabled) return;
  bool any = false;
  for (std::size_t i = 0; i < out_.accessors.size(); ++i) {
    const int view = out_.accessors[i].bufferView;
    if (view < 0 || (i < draco_owned_.size() && draco_owned_[i])) continue;
    any = compress_view(std::size_t(view), i) || any;
  }
  if (!any) return;
  // The views in order again: compressed bytes in buffers[0], their views in the fallback.
  std::size_t bin = 0;
  for (std::size_t k = 0; k < views_.size(); ++k) {
    bin = (bin + 3) & ~std::size_t(3);
    json& ext = meshopt_views_[k];
    if (!ext.is_null()) {
      auto& view = out_.bufferViews[k];
      fallback_size_ = (fallback_size_ + 3) & ~std::size_t(3);
      view.buffer = 1;
      view.byteOffset = fallback_size_;
      fallback_size_ += view.byteLength;
      ext["byteOffset"] = bin;
    } else {
      out_.bufferViews[k].byteOffset = bin;
    }
    view_offsets_[k] = bin;
    bin += views_[k].size;
  }
  bin_size_ = bin;
}

// Compresses bufferView `view`, which holds accessor `accessor`; false where it stays as it is.
bool GltfWriter::compress_view(std::size_t view, std::size_t accessor) {
  const tinygltf::Accessor& a = out_.accessors[accessor];
  const ViewBytes& bytes = views_[view];
  const std::size_t count = a.count;
  std::string mode = "ATTRIBUTES";
  std::size_t stride = out_.bufferViews[view].byteStride;
  if (stride == 0) stride = io::buffer_element_size(a.type, a.componentType);
  std::vector<std::uint8_t> encoded;
  if (usage_[accessor] == kIndex) {
    stride = std::size_t(component_size(a.componentType));
    if (stride != 2 && stride != 4) return false;
    std::vector<std::uint32_t> indices(count);
    std::uint32_t max = 0;
    for (std::size_t k = 0; k < count; ++k) {
      if (stride == 2) {
        std::uint16_t v;
        std::memcpy(&v, bytes.data + 2 * k, 2);
        indices[k] = v;
      } else {
        std::memcpy(&indices[k], bytes.data + 4 * k, 4);
      }
      max = std::max(max, indices[k]);
    }
    bool triangles = count % 3 == 0;
    for (const auto& mesh : out_.meshes)
      for (const auto& p : mesh.primitives)
        if (p.indices == int(accessor) && p.mode != TINYGLTF_MODE_TRIANGLES) triangles = false;
    mode = triangles ? "TRIANGLES" : "INDICES";
    const std::size_t vertices = std::size_t(max) + 1;
    encoded.resize(triangles ? meshopt_encodeIndexBufferBound(count, vertices)
                             : meshopt_encodeIndexSequenceBound(count, vertices));
    encoded.resize(
        triangles
            ? meshopt_encodeIndexBuffer(encoded.data(), encoded.size(), indices.data(), count)
            : meshopt_encodeIndexSequence(encoded.data(), encoded.size(), indices.data(), count));
  } else {
    if (stride % 4 != 0 || stride > 256) return false;
    encoded.resize(meshopt_encodeVertexBufferBound(count, stride));
    encoded.resize(
        meshopt_encodeVertexBuffer(encoded.data(), encoded.size(), bytes.data, count, stride));
  }
  // Kept where it saves more than the extension's JSON text costs (about 140 bytes): many small
  // views (world placement of an instanced scene) would otherwise grow the file.
  constexpr std::size_t kJsonCost = 160;
  if (count * stride != bytes.size || encoded.empty() || encoded.size() + kJsonCost >= bytes.size)
    return false;
  meshopt_views_[view] = {{"buffer", 0},
                          {"byteLength", encoded.size()},
                          {"byteStride", stride},
                          {"count", count},
                          {"mode", mode}};
  views_[view] = ViewBytes::own(std::move(encoded));
  return true;
}

}  // namespace curvify::io::gltf
