// glTF reading: read_gltf and the order of its stages (gltf_reader.h says why the order is
// what keeps a hostile file harmless), from the mapped file to a checked Scene that holds every
// accessor's data and no buffers.
#include <algorithm>

#include "gltf_reader.h"

namespace curvify {
namespace io::gltf {

namespace {

void remove_extension(std::vector<std::string>& list, const std::string& name) {
  list.erase(std::remove(list.begin(), list.end(), name), list.end());
}

}  // namespace

Scene GltfReader::read() {
  json root;
  read_container(root);
  check_version(root);
  check_integers(root);
  prepare_buffers(root);
  decode_meshopt_views(root);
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
  select_draco_primitives(m);
  for (std::size_t i = 0; i < m.accessors.size(); ++i) check_accessor(m, i);
  scene.data.resize(m.accessors.size());
  for (std::size_t i = 0; i < m.accessors.size(); ++i) {
    if (draco_accessors_.count(i)) continue;
    const auto& a = m.accessors[i];
    charge_decoded(
        a.count,
        std::uint64_t(component_count(a.type)) * std::uint64_t(component_size(a.componentType)),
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
    remove_extension(*list, "EXT_meshopt_compression");
    remove_extension(*list, "KHR_meshopt_compression");
    remove_extension(*list, "KHR_mesh_quantization");
  }
  dequantize(scene);
  check_primitives(scene);
  triangulate_strips_and_fans(scene);
  check_scene(scene, what_);
  return scene;
}

}  // namespace io::gltf

Scene read_gltf(const std::filesystem::path& file, const ReadOptions& options) {
  io::gltf::GltfReader reader(file, options);
  return reader.read();
}

}  // namespace curvify
