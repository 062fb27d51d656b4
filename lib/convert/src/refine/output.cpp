// The refined faces back as one RefinedPatch per input patch: followers take their leaders'
// faces, faces are grouped by the input triangle they came from, new vertices get their recipes
// in each patch's numbering (refiner.h).

#include "refiner.h"

namespace curvify::refine_detail {

RefineResult Refiner::output() {
  RefineResult result;
  // A conversion's peak memory was here: the faces (64 bytes each, two a vertex), the ported
  // points and the output's arrays (about 100 bytes a vertex) alive together. Now the ported
  // points go first (output needs none), the indices are written as global wedge ids and the
  // faces freed before the new vertices are written, then the indices renumbered: peak RSS of
  // the far floor at tolerance 0.0004 fell from 240 to 170 MiB (333 to 236 bytes a vertex).
  p4_.release();
  double max_s2 = 0;
  FacesByOrigin leaders = live_faces_by_origin(max_s2);
  result.max_deviation = ctx_.distance_of(max_s2) * params_.radius;
  result.precision_limited_edges = precision_limited_;
  result.nonmanifold_edges = nonmanifold_edges_;
  result.degenerate_faces = degenerate_faces_;
  result.duplicate_faces = duplicate_faces_;
  result.removed_vertices = removed_vertices_;
  result.merged_vertices = merged_vertices_;

  result.patches.resize(patches_.size());
  {
    FollowerFaces copies;
    for (const Follower& fl : followers_) copy_to_follower(fl, leaders, copies);
    write_indices(group_with_followers(std::move(leaders), copies), copies, result);
  }
  faces_.release();
  const convert_detail::HugeVector<std::uint32_t> local = write_new_vertices(result);
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    const std::uint32_t base = wedge_base_[p];
    for (std::uint32_t& i : result.patches[p].indices)
      i = i < original_wedges_ ? i - base : local[i - original_wedges_];
  }
  return result;
}

Refiner::FacesByOrigin Refiner::live_faces_by_origin(double& max_s2) const {
  const std::uint32_t n_origins = face_base_.back();
  FacesByOrigin g;
  g.start.assign(n_origins + 1, 0);
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const Face& x = faces_[f];
    g.start[x.origin + 1] += !x.dead;
    if (!x.dead) max_s2 = std::max(max_s2, double(x.dev_s2));
  }
  for (std::uint32_t i = 0; i < n_origins; ++i) g.start[i + 1] += g.start[i];
  g.order.resize(faces_.size());
  convert_detail::HugeVector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::uint32_t f = 0; f < faces_.size(); ++f)
    if (!faces_[f].dead) g.order[fill[faces_[f].origin]++] = f;
  g.order.resize(g.start[n_origins]);
  return g;
}

// A follower repeats its leader's faces with its own wedges (new ones where its corners differ
// from the leader's) and its own orientation.
void Refiner::copy_to_follower(const Follower& fl, const FacesByOrigin& leaders,
                               FollowerFaces& copies) {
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
  const std::size_t lp = std::upper_bound(face_base_.begin(), face_base_.end(), fl.leader_origin) -
                         face_base_.begin() - 1;
  const std::size_t lt = std::size_t(fl.leader_origin - face_base_[lp]) * 3;
  std::uint32_t lv[3];
  for (int k = 0; k < 3; ++k) lv[k] = wedge_vertex_[wedge_base_[lp] + patches_[lp].indices[lt + k]];
  const std::uint32_t fv0 = corner_of[0][0], fv1 = corner_of[1][0];
  bool reversed = true;
  for (int k = 0; k < 3; ++k)
    if (lv[k] == fv0 && lv[(k + 1) % 3] == fv1) reversed = false;
  for (std::uint32_t i = leaders.start[fl.leader_origin]; i < leaders.start[fl.leader_origin + 1];
       ++i) {
    const Face& x = faces_[leaders.order[i]];
    std::array<std::uint32_t, 3> w;
    if (!x.touched) {
      w = {fl.w[0], fl.w[1], fl.w[2]};
    } else {
      for (int k = 0; k < 3; ++k) w[k] = map(map, x.w[k]);
      if (reversed) std::swap(w[1], w[2]);
    }
    copies.origin.push_back(fl.origin);
    copies.w.push_back(w);
  }
}

// Grouped by the face they came from (counting sort on the origin): untouched faces come out
// exactly as they were given, refined ones in place of their origin. Face f >= faces_.size()
// is the followers' copy f - faces_.size(). Without followers the leaders' grouping is the
// output's.
Refiner::FacesByOrigin Refiner::group_with_followers(FacesByOrigin leaders,
                                                     const FollowerFaces& copies) const {
  if (copies.origin.empty()) return leaders;
  const std::uint32_t n_origins = face_base_.back();
  const std::uint32_t n_faces = std::uint32_t(faces_.size());
  const std::uint32_t total = n_faces + std::uint32_t(copies.origin.size());
  auto origin_of = [&](std::uint32_t f) {
    return f < n_faces ? faces_[f].origin : copies.origin[f - n_faces];
  };
  auto live = [&](std::uint32_t f) { return f >= n_faces || !faces_[f].dead; };
  FacesByOrigin g;
  g.start.assign(n_origins + 1, 0);
  for (std::uint32_t f = 0; f < total; ++f) g.start[origin_of(f) + 1] += live(f);
  for (std::uint32_t i = 0; i < n_origins; ++i) g.start[i + 1] += g.start[i];
  g.order.resize(g.start[n_origins]);
  convert_detail::HugeVector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::uint32_t f = 0; f < total; ++f)
    if (live(f)) g.order[fill[origin_of(f)]++] = f;
  return g;
}

// Per patch: the new vertices' recipes and positions. Returns each new wedge's local id in its
// patch (originals first, then new wedges in creation order).
convert_detail::HugeVector<std::uint32_t> Refiner::write_new_vertices(RefineResult& result) const {
  convert_detail::HugeVector<std::uint32_t> wedge_patch(new_wedges_.size());
  {
    std::vector<std::size_t> per_patch(patches_.size(), 0);
    for (std::size_t k = 0; k < new_wedges_.size(); ++k) {
      wedge_patch[k] =
          patch_of_new(new_wedges_[k], std::span<const std::uint32_t>(wedge_patch.data(), k));
      if (new_wedges_[k].vertex != kRemovedVertex) ++per_patch[wedge_patch[k]];
    }
    for (std::size_t p = 0; p < patches_.size(); ++p) {
      RefinedPatch& out = result.patches[p];
      out.new_vertices.reserve(per_patch[p]);
      out.new_positions.reserve(per_patch[p]);
      convert_detail::advise_huge_pages(out.new_vertices.data(),
                                        per_patch[p] * sizeof(VertexRecipe));
      convert_detail::advise_huge_pages(out.new_positions.data(), per_patch[p] * sizeof(Vec3));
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
  return local;
}

// Per patch: the grouped faces' corners as global wedge ids (output() renumbers them).
void Refiner::write_indices(const FacesByOrigin& grouped, const FollowerFaces& copies,
                            RefineResult& result) const {
  const std::uint32_t n_faces = std::uint32_t(faces_.size());
  auto corners_of = [&](std::uint32_t f) {
    return f < n_faces
               ? std::array<std::uint32_t, 3>{faces_[f].w[0], faces_[f].w[1], faces_[f].w[2]}
               : copies.w[f - n_faces];
  };
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    RefinedPatch& out = result.patches[p];
    const std::uint32_t first = grouped.start[face_base_[p]];
    const std::uint32_t last = grouped.start[face_base_[p + 1]];
    out.indices.reserve(std::size_t(last - first) * 3);
    convert_detail::advise_huge_pages(out.indices.data(),
                                      out.indices.capacity() * sizeof(std::uint32_t));
    for (std::uint32_t i = first; i < last; ++i) {
      // Grouped by origin, the faces lie all over the array: fetched ahead, as in run.
      if (i + kPrefetchOutput < last && grouped.order[i + kPrefetchOutput] < n_faces)
        prefetch_face(grouped.order[i + kPrefetchOutput]);
      for (const std::uint32_t wedge : corners_of(grouped.order[i])) out.indices.push_back(wedge);
    }
  }
}

}  // namespace curvify::refine_detail
