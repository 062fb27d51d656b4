// glTF writing, Draco: each triangle primitive without morph targets compressed with
// KHR_draco_mesh_compression (draco_codec.cpp), with accessors of its own that describe what
// a decoder gets back.
#include "gltf_writer.h"

namespace curvify::io::gltf {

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

}  // namespace curvify::io::gltf
