// The finish phase of a unit (unit_converter.h), run in unit order: the phases' warnings and
// errors given out, the refined triangles stored within the triangle cap, morph target poses
// and lines refined, the written tolerance certified, every primitive ported (port.cpp).
#include <algorithm>
#include <cmath>

#include "curvify/parallel.h"
#include "port.h"
#include "unit_converter.h"

namespace curvify::convert_detail {

void UnitConverter::finish() {
  holding_ = false;
  for (const std::string& w : held_) c_.warn(w);
  held_.clear();
  if (error_) std::rethrow_exception(error_);
  apply_refinement();
  refine_morph_targets_of_unit();
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    if (active_[pi] && is_line_mode(mode_of(mesh.primitives[pi]))) refine_lines_of(pi);
  }
  if (c_.refine != Refine::none && c_.tolerance > 0)
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi)
      if (active_[pi]) certify(pi);
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi)
    if (active_[pi]) port_primitive(c_, u_, int(pi)), port_morph_targets(c_, u_, int(pi));
}

// The tolerance the file states is certified on what is written: every triangle and segment of
// the primitive, from its float32 POSITION and indices, by the measure curvify-inspect uses
// (triangle_deviation, segment_deviation). The refinement measured the same data, so this only
// fails where it could not split further (float32) or on a bug; either way the file would
// break its promise, so the conversion stops instead.
void UnitConverter::certify(std::size_t prim) {
  const tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  const int mode = mode_of(p);
  const bool triangles = mode == TINYGLTF_MODE_TRIANGLES;
  const bool lines = is_line_mode(mode);
  if (!triangles && !lines) return;
  const std::string where = prim_name(u_.mesh, prim);
  const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
  const std::vector<std::uint32_t> idx = indices_of(c_, p, pos.count, where);
  const DeviationContext ctx(c_.g, c_.radius);
  const unsigned threads = c_.options.threads;
  constexpr std::size_t kPiece = 4096;
  std::vector<Point4> ported(pos.count);
  std::vector<Vec3> x(pos.count);
  parallel_ranges(threads, pos.count, kPiece, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) x[i] = read_vec3(pos, i), ported[i] = ctx.port(x[i]);
  });
  // The worst element, the first one of equal worst deviations (pieces combine in order).
  using Worst = std::pair<double, std::size_t>;
  auto keep_worse = [](Worst& w, const Worst& piece) {
    if (piece.first > w.first) w = piece;
  };
  Worst worst_found{0.0, 0};
  if (triangles) {
    worst_found = parallel_reduce(
        threads, idx.size() / 3, kPiece, Worst{0.0, 0},
        [&](Worst& w, std::size_t t) {
          const std::uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
          keep_worse(w, {ctx.triangle_s2(x[a], x[b], x[c], ported[a], ported[b], ported[c]), t});
        },
        keep_worse);
  }
  double worst = worst_found.first;
  std::size_t worst_element = worst_found.second;
  auto record = [&](double s2, std::size_t element) {
    if (s2 > worst) worst = s2, worst_element = element;
  };
  if (!triangles) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
    const std::size_t step = mode == TINYGLTF_MODE_LINE ? 2 : 1;
    for (std::size_t i = 0; i + 1 < idx.size(); i += step) segments.push_back({idx[i], idx[i + 1]});
    if (mode == TINYGLTF_MODE_LINE_LOOP && idx.size() > 2)
      segments.push_back({idx.back(), idx.front()});
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const auto [a, b] = segments[k];
      record(ctx.segment_s2(x[a], x[b], ported[a], ported[b]), k);
    }
  }
  const double deviation = ctx.distance_of(worst) * c_.radius;
  c_.max_deviation = std::max(c_.max_deviation.value_or(0.0), deviation);
  // The refinement decides on the same values in double; the margin covers only the rounding
  // of its comparisons (s2 against the tolerance's s2).
  if (deviation > c_.tolerance * (1 + 1e-9))
    c_.fail(where + ": " + (triangles ? "triangle " : "segment ") + std::to_string(worst_element) +
            " deviates " + std::to_string(deviation) +
            " from its ideal surface, more than the tolerance " + std::to_string(c_.tolerance) +
            " (source units): float32 positions cannot be split further there; raise the tolerance "
            "or the radius");
}

void UnitConverter::store(std::size_t prim, VertexData out, std::vector<std::uint32_t> indices) {
  tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  std::size_t k = 0;
  for (auto& [name, acc] : p.attributes) {
    const std::string acc_name = c_.doc.accessors[acc].name;
    acc = c_.replace_accessor(acc, std::move(out.attributes[k++].data), acc_name);
  }
  for (std::size_t t = 0; t < p.targets.size(); ++t) {
    k = 0;
    for (auto& [name, acc] : p.targets[t])
      acc = c_.replace_accessor(acc, std::move(out.targets[t][k++].data));
  }
  p.indices = c_.replace_accessor(p.indices, AccessorData::from_indices(indices));
}

void UnitConverter::apply_refinement() {
  c_.pending_triangles -= triangles_in_;
  if (inputs_.empty()) {
    c_.committed_triangles += triangles_in_;
    return;
  }
  RefineResult& r = result_;
  std::size_t triangles_out = 0;
  for (const RefinedPatch& rp : r.patches) triangles_out += rp.indices.size() / 3;
  const std::size_t reserved = c_.committed_triangles + c_.pending_triangles;
  const std::size_t cap =
      c_.options.max_triangles > reserved ? c_.options.max_triangles - reserved : 0;
  if (triangles_out > cap)
    throw Error(ErrorKind::budget, {c_.file, mesh_name()},
                "refinement needs more than " + std::to_string(cap) + " triangles",
                Limit::triangles);
  if (r.nonmanifold_edges || r.degenerate_faces || r.duplicate_faces)
    c_.warn(mesh_name() + ": " + std::to_string(r.nonmanifold_edges) + " non-manifold edges, " +
            std::to_string(r.degenerate_faces) + " degenerate and " +
            std::to_string(r.duplicate_faces) +
            " duplicate (or reversed) triangles; all refined conformingly, none dropped");
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  for (std::size_t k = 0; k < inputs_.size(); ++k) {
    RefinedPatch& rp = r.patches[k];
    c_.committed_triangles += rp.indices.size() / 3;
    if (rp.new_vertices.empty()) {
      tinygltf::Primitive& p = mesh.primitives[inputs_[k].prim];
      if (flip_) {
        std::vector<std::uint32_t> idx(rp.indices.size());
        for (std::size_t i = 0; i < idx.size(); ++i)
          idx[i] = inputs_[k].kept[inputs_[k].indices[i]];
        p.indices = c_.replace_accessor(p.indices, AccessorData::from_indices(idx));
      }
      continue;
    }
    store(inputs_[k].prim, std::move(interpolated_[k]), std::move(rp.indices));
    rp = {};
  }
  inputs_ = {};
  interpolated_ = {};
}

}  // namespace curvify::convert_detail
