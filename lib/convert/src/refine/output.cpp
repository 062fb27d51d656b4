// The refined faces back as one RefinedPatch per input patch: followers take their leaders'
// faces, faces are grouped by the input triangle they came from, new vertices get their recipes
// in each patch's numbering (refiner.h).

#include "refiner.h"

namespace curvify::refine_detail {

RefineResult Refiner::output() {
  // Leaders' faces by origin, for the followers.
  const std::uint32_t n_origins = face_base_.back();
  convert_detail::HugeVector<std::uint32_t> start(n_origins + 1, 0);
  for (std::size_t f = 0; f < faces_.size(); ++f) start[faces_[f].origin + 1] += !faces_[f].dead;
  for (std::uint32_t i = 0; i < n_origins; ++i) start[i + 1] += start[i];
  convert_detail::HugeVector<std::uint32_t> order(faces_.size());  // live faces by origin
  {
    convert_detail::HugeVector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t f = 0; f < faces_.size(); ++f)
      if (!faces_[f].dead) order[fill[faces_[f].origin]++] = f;
    order.resize(start[n_origins]);
  }
  RefineResult result;
  double max_s2 = 0;
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (!faces_[f].dead) max_s2 = std::max(max_s2, double(faces_[f].dev_s2));
  result.max_deviation = ctx_.distance_of(max_s2) * params_.radius;
  result.precision_limited_edges = precision_limited_;
  result.nonmanifold_edges = nonmanifold_edges_;
  result.degenerate_faces = degenerate_faces_;
  result.duplicate_faces = duplicate_faces_;
  result.removed_vertices = removed_vertices_;
  result.merged_vertices = merged_vertices_;

  // Output faces: (origin, corner wedges); followers repeat their leader's faces with their own
  // wedges (new ones where their corners differ) and their own orientation.
  // Faces beyond faces_ (the followers' copies); face f >= faces_.size() is extra[f - size].
  convert_detail::HugeVector<std::uint32_t> out_origin;
  convert_detail::HugeVector<std::array<std::uint32_t, 3>> out_w;
  for (const Follower& fl : followers_) {
    std::uint32_t corner_of[3][2];  // welded vertex -> follower wedge
    for (int k = 0; k < 3; ++k) corner_of[k][0] = wedge_vertex_[fl.w[k]], corner_of[k][1] = fl.w[k];
    std::unordered_map<std::uint32_t, std::uint32_t> mapped;
    auto map = [&](auto&& self, std::uint32_t w) -> std::uint32_t {
      if (w < original_wedges_) {
        for (const auto& c : corner_of)
          if (c[0] == wedge_vertex_[w]) return c[1];
        return w;
      }
      if (const auto it = mapped.find(w); it != mapped.end()) return it->second;
      const NewWedge nw = new_wedges_[w - original_wedges_];
      std::uint32_t id = w;
      if (nw.parent_v == kInsideTriangle) {
        // Inside the leader's triangle: a blend of the follower's own corners, unless they are
        // the leader's.
        bool same = true;
        for (const std::uint32_t c : corners_of_origin(nw.parent_u))
          same = same && self(self, c) == c;
        if (!same) {
          id = original_wedges_ + std::uint32_t(new_wedges_.size());
          new_wedges_.push_back({fl.origin, kInsideTriangle, nw.vertex, 0.0f});
          wedge_vertex_.push_back(nw.vertex);
        }
        mapped.emplace(w, id);
        return id;
      }
      const std::uint32_t mu = self(self, nw.parent_u), mv = self(self, nw.parent_v);
      if (mu != nw.parent_u || mv != nw.parent_v) {
        id = original_wedges_ + std::uint32_t(new_wedges_.size());
        new_wedges_.push_back({mu, mv, nw.vertex, nw.t});
        wedge_vertex_.push_back(nw.vertex);
      }
      mapped.emplace(w, id);
      return id;
    };
    // Same orientation as the leader's original corners, or reversed?
    const std::size_t lp =
        std::upper_bound(face_base_.begin(), face_base_.end(), fl.leader_origin) -
        face_base_.begin() - 1;
    const std::size_t lt = std::size_t(fl.leader_origin - face_base_[lp]) * 3;
    std::uint32_t lv[3];
    for (int k = 0; k < 3; ++k)
      lv[k] = wedge_vertex_[wedge_base_[lp] + patches_[lp].indices[lt + k]];
    const std::uint32_t fv0 = corner_of[0][0], fv1 = corner_of[1][0];
    bool reversed = true;
    for (int k = 0; k < 3; ++k)
      if (lv[k] == fv0 && lv[(k + 1) % 3] == fv1) reversed = false;
    for (std::uint32_t i = start[fl.leader_origin]; i < start[fl.leader_origin + 1]; ++i) {
      const Face& x = faces_[order[i]];
      std::array<std::uint32_t, 3> w;
      if (!x.touched) {
        w = {fl.w[0], fl.w[1], fl.w[2]};
      } else {
        for (int k = 0; k < 3; ++k) w[k] = map(map, x.w[k]);
        if (reversed) std::swap(w[1], w[2]);
      }
      out_origin.push_back(fl.origin);
      out_w.push_back(w);
    }
  }
  // Grouped by the face they came from (counting sort on the origin): untouched faces come out
  // exactly as they were given, refined ones in place of their origin.
  const std::uint32_t n_faces = std::uint32_t(faces_.size());
  auto origin_of = [&](std::uint32_t f) {
    return f < n_faces ? faces_[f].origin : out_origin[f - n_faces];
  };
  auto corners_of = [&](std::uint32_t f) {
    return f < n_faces
               ? std::array<std::uint32_t, 3>{faces_[f].w[0], faces_[f].w[1], faces_[f].w[2]}
               : out_w[f - n_faces];
  };
  // Without followers the leaders' grouping is the output's.
  convert_detail::HugeVector<std::uint32_t> out_start, out_order;
  if (!out_origin.empty()) {
    const std::uint32_t total = n_faces + std::uint32_t(out_origin.size());
    out_start.assign(n_origins + 1, 0);
    auto live = [&](std::uint32_t f) { return f >= n_faces || !faces_[f].dead; };
    for (std::uint32_t f = 0; f < total; ++f) out_start[origin_of(f) + 1] += live(f);
    for (std::uint32_t i = 0; i < n_origins; ++i) out_start[i + 1] += out_start[i];
    out_order.resize(out_start[n_origins]);
    convert_detail::HugeVector<std::uint32_t> fill(out_start.begin(), out_start.end() - 1);
    for (std::uint32_t f = 0; f < total; ++f)
      if (live(f)) out_order[fill[origin_of(f)]++] = f;
  } else {
    out_start.swap(start);
    out_order.swap(order);
  }

  // Per patch: local vertex ids (originals, then new wedges in creation order).
  result.patches.resize(patches_.size());
  convert_detail::HugeVector<std::uint32_t> wedge_patch(new_wedges_.size());
  {
    std::vector<std::size_t> per_patch(patches_.size(), 0);
    for (std::size_t k = 0; k < new_wedges_.size(); ++k) {
      wedge_patch[k] =
          patch_of_new(new_wedges_[k], std::span<const std::uint32_t>(wedge_patch.data(), k));
      if (new_wedges_[k].vertex != kRemovedVertex) ++per_patch[wedge_patch[k]];
    }
    for (std::size_t p = 0; p < patches_.size(); ++p) {
      result.patches[p].new_vertices.reserve(per_patch[p]);
      result.patches[p].new_positions.reserve(per_patch[p]);
    }
  }
  convert_detail::HugeVector<std::uint32_t> local(new_wedges_.size());
  for (std::size_t k = 0; k < new_wedges_.size(); ++k) {
    const NewWedge& nw = new_wedges_[k];
    if (nw.vertex == kRemovedVertex) continue;
    const std::uint32_t p = wedge_patch[k];
    RefinedPatch& out = result.patches[p];
    const std::uint32_t base = wedge_base_[p];
    auto to_local = [&](std::uint32_t wedge) {
      return wedge < original_wedges_ ? wedge - base : local[wedge - original_wedges_];
    };
    local[k] = std::uint32_t(patches_[p].positions.size() + out.new_vertices.size());
    VertexRecipe r;
    if (nw.parent_v == kInsideTriangle) {
      // Barycentric coordinates of the point in its input triangle (has_area_: not degenerate).
      const std::array<std::uint32_t, 3> c = corners_of_origin(nw.parent_u);
      const Vec3 a = pos_[wedge_vertex_[c[0]]];
      const Vec3 e0 = pos_[wedge_vertex_[c[1]]] - a, e1 = pos_[wedge_vertex_[c[2]]] - a;
      const Vec3 d = pos_[nw.vertex] - a;
      const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1);
      const double d20 = dot(d, e0), d21 = dot(d, e1), den = d00 * d11 - d01 * d01;
      for (int j = 0; j < 3; ++j) r.parent[j] = c[j] - base;
      r.w1 = (d11 * d20 - d01 * d21) / den;
      r.w2 = (d00 * d21 - d01 * d20) / den;
    } else {
      r.parent[0] = r.parent[2] = to_local(nw.parent_u);
      r.parent[1] = to_local(nw.parent_v);
      r.w1 = double(nw.t);
    }
    out.new_vertices.push_back(r);
    out.new_positions.push_back(pos_[nw.vertex]);
  }
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    RefinedPatch& out = result.patches[p];
    const std::uint32_t base = wedge_base_[p];
    const std::uint32_t first = out_start[face_base_[p]], last = out_start[face_base_[p + 1]];
    out.indices.reserve(std::size_t(last - first) * 3);
    for (std::uint32_t i = first; i < last; ++i)
      for (const std::uint32_t wedge : corners_of(out_order[i]))
        out.indices.push_back(wedge < original_wedges_ ? wedge - base
                                                       : local[wedge - original_wedges_]);
  }
  return result;
}

}  // namespace curvify::refine_detail
