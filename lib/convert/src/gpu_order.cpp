// GPU order (gpu_order.h): meshopt_optimizeVertexCache for the triangles of each indexed triangle
// primitive. A deterministic function of the index list, primitive by primitive, so the output is
// the same for every thread count. The vertices keep their order: meshopt_optimizeVertexFetchRemap
// measured no overfetch gain on the samples (0.997 to 1.0 either way) and made the --meshopt and
// gzip output of the generated meshes up to 2.7 times larger (docs/benchmarks.md, "GPU order").
#include "gpu_order.h"

#include <meshoptimizer.h>

#include <map>
#include <vector>

#include "curvify/parallel.h"

namespace curvify::convert_detail {

namespace {

// The primitives that share one index accessor (the copies of a mesh that placement
// duplicated and refinement left alone share it, each with its own baked positions) are
// ordered once, together.
void order_triangles(Converter& c, const tinygltf::Primitive& p) {
  AccessorData& index_data = c.scene.data[std::size_t(p.indices)];
  const std::size_t vertex_count = c.scene.data[std::size_t(p.attributes.at("POSITION"))].count;
  const std::vector<std::uint32_t> in = index_data.to_indices();
  std::vector<std::uint32_t> out(in.size());
  meshopt_optimizeVertexCache(out.data(), in.data(), in.size(), vertex_count);
  // In the data's own component type (the values only move).
  for (std::size_t i = 0; i < out.size(); ++i) index_data.set(i, 0, out[i]);
}

}  // namespace

void order_for_gpu(Converter& c) {
  std::vector<int> references(c.doc.accessors.size(), 0);
  for_each_accessor_reference(c.doc, [&](int& acc) {
    if (acc >= 0 && std::size_t(acc) < references.size()) ++references[std::size_t(acc)];
  });
  std::map<int, std::pair<const tinygltf::Primitive*, int>> users;  // indices -> first, count
  for (const auto& mesh : c.doc.meshes)
    for (const auto& p : mesh.primitives) {
      const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES || p.indices < 0 || !p.attributes.count("POSITION"))
        continue;
      auto [it, fresh] = users.try_emplace(p.indices, &p, 0);
      ++it->second.second;
    }
  std::vector<const tinygltf::Primitive*> ordered;  // in index accessor order
  for (const auto& [indices, user] : users)
    // Another user of the indices (a primitive of another mode) keeps them as they are.
    if (references[std::size_t(indices)] == user.second) ordered.push_back(user.first);
  parallel_for(c.options.threads, ordered.size(),
               [&](std::size_t k) { order_triangles(c, *ordered[k]); });
}

}  // namespace curvify::convert_detail
