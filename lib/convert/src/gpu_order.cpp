// GPU order (gpu_order.h): meshopt_optimizeVertexCache for the triangles, then
// meshopt_optimizeVertexFetchRemap for the vertices. Both are deterministic functions of the
// index list, and each primitive is ordered on its own, so the output is the same for every
// thread count.
#include "gpu_order.h"

#include <meshoptimizer.h>

#include <cstring>
#include <map>
#include <vector>

#include "curvify/parallel.h"

namespace curvify::convert_detail {

namespace {

// The accessors that hold one value per vertex of the primitive: attributes and morph targets.
std::vector<int> vertex_accessors(const tinygltf::Primitive& p) {
  std::vector<int> out;
  for (const auto& [name, acc] : p.attributes) out.push_back(acc);
  for (const auto& target : p.targets)
    for (const auto& [name, acc] : target) out.push_back(acc);
  return out;
}

// Writes `indices` over the index data in its own component type (the values only move).
void store_indices(AccessorData& d, const std::vector<std::uint32_t>& indices) {
  const std::size_t size = d.element_size();
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const std::uint32_t v = indices[i];
    std::uint8_t* at = d.bytes.data() + i * size;
    if (size == 4) {
      std::memcpy(at, &v, 4);
    } else if (size == 2) {
      const auto s = std::uint16_t(v);
      std::memcpy(at, &s, 2);
    } else {
      *at = std::uint8_t(v);
    }
  }
}

// Element i of `d` moves to remap[i].
void permute(AccessorData& d, const std::vector<std::uint32_t>& remap) {
  const std::size_t size = d.element_size();
  std::vector<std::uint8_t> out(d.bytes.size());
  for (std::size_t i = 0; i < remap.size(); ++i)
    std::memcpy(out.data() + std::size_t(remap[i]) * size, d.bytes.data() + i * size, size);
  d.bytes = std::move(out);
}

// The primitives that share one index accessor (the copies of a mesh that placement
// duplicated and refinement left alone share it, each with its own baked positions) are
// ordered together: the triangle order depends on the indices alone, and the vertex order, one
// permutation for all of them, when no other primitive uses their vertex accessors.
struct Job {
  std::vector<tinygltf::Primitive*> primitives;
  std::vector<int> vertex_accessors;  // distinct, of all of them; empty: triangle order only
};

void order_primitives(Converter& c, const Job& job) {
  const tinygltf::Primitive& p = *job.primitives.front();
  AccessorData& index_data = c.scene.data[std::size_t(p.indices)];
  const std::size_t vertex_count = c.scene.data[std::size_t(p.attributes.at("POSITION"))].count;
  const std::vector<std::uint32_t> in = index_data.to_indices();
  std::vector<std::uint32_t> out(in.size());
  meshopt_optimizeVertexCache(out.data(), in.data(), in.size(), vertex_count);
  if (!job.vertex_accessors.empty()) {
    std::vector<std::uint32_t> remap(vertex_count);
    std::size_t next =
        meshopt_optimizeVertexFetchRemap(remap.data(), out.data(), out.size(), vertex_count);
    // Vertices no triangle uses stay (nothing vanishes), last, in their old order.
    for (std::uint32_t& r : remap)
      if (r == ~0u) r = std::uint32_t(next++);
    for (std::uint32_t& i : out) i = remap[i];
    for (const int acc : job.vertex_accessors) permute(c.scene.data[std::size_t(acc)], remap);
  }
  store_indices(index_data, out);
}

}  // namespace

void order_for_gpu(Converter& c) {
  std::vector<int> references(c.doc.accessors.size(), 0);
  for_each_accessor_reference(c.doc, [&](int& acc) {
    if (acc >= 0 && std::size_t(acc) < references.size()) ++references[std::size_t(acc)];
  });
  std::map<int, std::size_t> job_of;  // index accessor -> job, jobs in document order
  std::vector<Job> jobs;
  for (auto& mesh : c.doc.meshes)
    for (auto& p : mesh.primitives) {
      const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES || p.indices < 0 || !p.attributes.count("POSITION"))
        continue;
      const auto [it, fresh] = job_of.try_emplace(p.indices, jobs.size());
      if (fresh) jobs.emplace_back();
      jobs[it->second].primitives.push_back(&p);
    }
  std::vector<Job> ordered;
  for (Job& job : jobs) {
    const tinygltf::Primitive& first = *job.primitives.front();
    // Another user of the indices (a primitive of another mode) keeps them as they are.
    if (references[std::size_t(first.indices)] != int(job.primitives.size())) continue;
    const std::size_t count = c.scene.data[std::size_t(first.attributes.at("POSITION"))].count;
    std::map<int, int> uses;  // within the job; an accessor may serve as two attributes
    for (const tinygltf::Primitive* p : job.primitives)
      for (const int acc : vertex_accessors(*p)) ++uses[acc];
    bool alone = true;
    for (const auto& [acc, n] : uses)
      alone &= references[std::size_t(acc)] == n && c.scene.data[std::size_t(acc)].count == count;
    if (alone)
      for (const auto& [acc, n] : uses) job.vertex_accessors.push_back(acc);
    ordered.push_back(std::move(job));
  }
  parallel_for(c.options.threads, ordered.size(),
               [&](std::size_t k) { order_primitives(c, ordered[k]); });
}

}  // namespace curvify::convert_detail
