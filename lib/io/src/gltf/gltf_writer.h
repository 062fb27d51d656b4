// The glTF writer's internal header: the GltfWriter class, whose work is split by stage over
// write_gltf.cpp (the order of the stages and the files), write_layout.cpp (the buffer: views,
// accessors, images), write_draco.cpp (Draco-compressed primitives), write_meshopt.cpp
// (EXT_meshopt_compression) and write_json.cpp (the JSON document).
//
// Layout: one buffer; one bufferView per accessor, in accessor order, each starting on a
// 4-byte boundary, with `target` set for vertex attributes and indices; vertex elements
// whose size is not a multiple of 4 get a padded byteStride (glTF 2.0, 3.6.2.4); then the
// Draco blobs, then (for .glb) the images. With meshopt, the compressed views' bytes take
// their places in that buffer and the views themselves index a fallback buffer (buffers[1]).
// Indices use UNSIGNED_SHORT when every value is below 65535, else UNSIGNED_INT (never
// UNSIGNED_BYTE: WebGPU and several engines cannot draw it, and the 2 bytes it saves per index
// rarely matter). Every accessor gets min/max.
//
// The JSON comes from tinygltf's serializer; we then add what it leaves out (the buffer,
// accessor extensions, sampler names, skin extras, ...) and put back the original text of
// every extras/extensions object that was not changed (see json_value.cpp). nlohmann's
// sorted objects and no timestamps make the output byte-identical for the same scene.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io_internal.h"

namespace curvify::io::gltf {

namespace fs = std::filesystem;
using nlohmann::json;

// How an accessor is used (bits): decides its bufferView's target and layout.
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

// The per-component min and max of an accessor's data (empty when a column is all NaN, or
// for a component type glTF does not know).
void min_max(const AccessorData& d, std::vector<double>& mn, std::vector<double>& mx);

// A copy of the document without the image bytes (which may be large and are written
// straight from the scene).
tinygltf::Model copy_without_image_bytes(const tinygltf::Model& m);

class GltfWriter {
 public:
  GltfWriter(const Scene& scene, const fs::path& file, const WriteOptions& options)
      : scene_(scene), file_(file), what_(file.string()), options_(options) {}

  void write();

 private:
  void warn(const std::string& message) const {
    if (options_.warn) options_.warn(what_ + ": " + message);
  }
  // The buffer (write_layout.cpp).
  std::size_t add_view(ViewBytes bytes, int target, std::size_t stride);
  void analyse_usage();
  void lay_out_accessors();
  void lay_out_images();
  // Draco (write_draco.cpp) and meshopt (write_meshopt.cpp).
  void compress_with_draco();
  void compress_with_meshopt();
  bool compress_view(std::size_t view, std::size_t accessor);
  // The JSON (write_json.cpp).
  json serialize();
  void put_back_object_extras(json& j) const;
  void put_back_material_extras(json& j) const;
  void put_back_root_extras(json& j) const;
  // The files (write_gltf.cpp).
  void write_glb(const std::string& text) const;
  void write_gltf(std::string text) const;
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
  // meshopt: per bufferView its EXT_meshopt_compression object (null: not compressed), and
  // the size of the fallback buffer (buffers[1]) that the compressed views' byteOffsets index.
  std::vector<json> meshopt_views_;
  std::size_t fallback_size_ = 0;
};

}  // namespace curvify::io::gltf
