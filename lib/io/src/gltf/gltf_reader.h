// The glTF reader's internal header: the GltfReader class, whose work is split by stage over
// read_gltf.cpp (the order of the stages), container.cpp (1), json_checks.cpp (2) and
// document.cpp (3 and 4).
//
// Reading glTF 2.0 (.gltf with external files or data: URIs, and .glb) into a Scene. The order
// of work is what keeps a hostile file harmless:
//  1. the GLB container is checked (chunk lengths against the file size);
//  2. the JSON is parsed with nlohmann and the parts that lead to reads are checked: integer
//     fields, buffer sizes, buffer views against their buffers, URIs against the asset's
//     folder; meshopt-compressed buffer views are decoded into buffers of their own. Every external
//     file and data: URI is loaded by us, and the JSON handed to tinygltf names them by tokens that
//     our file-system callbacks serve, so tinygltf itself never touches the file system;
//  3. tinygltf builds the document (all of glTF's object kinds, extensions, extras);
//  4. every reference is checked (check_document), then every accessor against its buffer
//     view, before any data is copied; then accessors are decoded into packed arrays,
//     Draco is decoded, quantized attributes are made float, index values and positions
//     are checked, and strips and fans become triangle lists.
#pragma once

#include <cstdint>
#include <filesystem>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io_internal.h"

namespace curvify::io::gltf {

namespace fs = std::filesystem;
using nlohmann::json;

// Where an image's bytes come from: a file or data: URI read in stage 2, or a buffer view
// copied out in stage 4.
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
      : file_(file),
        what_(file.string()),
        options_(options),
        folder_(file.parent_path().empty() ? fs::path(".") : file.parent_path()) {}

  Scene read();

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw Error(ErrorKind::input, {what_, where}, why);
  }
  // A limit of ReadOptions::max_bytes reached: a budget error, for the tool to advise on.
  [[noreturn]] void fail_over_budget(const std::string& where, const std::string& why) const {
    throw Error(ErrorKind::budget, {what_, where}, why, Limit::bytes);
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
      fail_over_budget(where, "external data exceeds the limit of " +
                                  std::to_string(options_.max_bytes) + " bytes");
    external_bytes_ += bytes;
  }
  void charge_decoded(std::uint64_t count, std::uint64_t element, const std::string& where) {
    std::uint64_t total = 0;
    if (!mul_add(count, element, decoded_bytes_, total) || total > options_.max_bytes)
      fail_over_budget(where, "decoded data would exceed the limit of " +
                                  std::to_string(options_.max_bytes) + " bytes");
    decoded_bytes_ = total;
  }

  // 1. container and JSON (container.cpp).
  void read_container(json& root);

  // 2. checks and preparation on the JSON (json_checks.cpp).
  void check_version(const json& root) const;
  void check_integers(const json& root) const;
  void check_buffer_integers(const json& root) const;  // buffers, bufferViews, accessors
  void check_mesh_integers(const json& root) const;
  void check_node_integers(const json& root) const;  // nodes, skins
  void check_animation_integers(const json& root) const;
  void check_index(const json& object, const char* key, const std::string& where,
                   bool required) const;
  void check_size(const json& object, const char* key, const std::string& where,
                  bool required) const;
  void check_index_array(const json& object, const char* key, const std::string& where) const;
  const json& root_array(const json& root, const char* name) const;
  void prepare_buffers(json& root);
  void prepare_images(json& root);
  void detach_unviewed_indices(json& root);
  // EXT_/KHR_meshopt_compression (meshopt_views.cpp).
  bool is_meshopt_fallback(const json& buffer) const;
  void decode_meshopt_views(json& root);
  std::vector<std::uint8_t> decode_meshopt_view(const json& view, const json& ext,
                                                const std::string& where);
  void check_meshopt_filter(const std::string& filter, const std::string& mode,
                            std::uint64_t stride, const std::string& where) const;

  // 3. tinygltf builds the document and 4. checks and decoding on it (document.cpp).
  void load_document(const json& root, tinygltf::Model& model);
  void check_buffer_views(const tinygltf::Model& m) const;
  void select_draco_primitives(tinygltf::Model& m);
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
  MappedFile file_map_;
  std::vector<MappedFile> mappings_;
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
  std::set<std::size_t> fallback_buffers_;  // meshopt fallback buffers: never read
  std::set<std::size_t> draco_accessors_;   // filled from Draco data, not from buffer views
  std::vector<std::pair<std::size_t, std::size_t>> draco_primitives_;
};

}  // namespace curvify::io::gltf
