// glTF writing: write_scene and the order of its stages (gltf_writer.h describes the layout),
// then the files: the .glb container, or the .gltf with its .bin and image files.
#include <algorithm>
#include <array>
#include <limits>

#include "gltf_writer.h"

namespace curvify {
namespace io::gltf {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

}  // namespace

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
  if (options_.draco.enabled && options_.meshopt.enabled)
    throw Error(what_ + ": Draco and meshopt compression exclude each other (choose one)");

  out_ = copy_without_image_bytes(scene_.document);
  analyse_usage();
  compress_with_draco();
  lay_out_accessors();
  lay_out_images();
  compress_with_meshopt();
  for (const char* name :
       {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_meshopt_compression"})
    for (auto* list : {&out_.extensionsUsed, &out_.extensionsRequired})
      list->erase(std::remove(list->begin(), list->end(), name), list->end());
  if (used_draco_) {
    out_.extensionsUsed.push_back("KHR_draco_mesh_compression");
    out_.extensionsRequired.push_back("KHR_draco_mesh_compression");
  }
  if (fallback_size_ > 0) {
    out_.extensionsUsed.push_back("EXT_meshopt_compression");
    out_.extensionsRequired.push_back("EXT_meshopt_compression");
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

  if (binary_)
    write_glb(text);
  else
    write_gltf(std::move(text));
}

void GltfWriter::write_glb(const std::string& text) const {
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
}

void GltfWriter::write_gltf(std::string text) const {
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

}  // namespace io::gltf

void write_scene(const Scene& scene, const std::filesystem::path& file,
                 const WriteOptions& options) {
  io::gltf::GltfWriter writer(scene, file, options);
  writer.write();
}

}  // namespace curvify
