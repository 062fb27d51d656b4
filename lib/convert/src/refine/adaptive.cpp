// Adaptive refinement: what to do with one face (process) and the rounds that visit the faces
// (run); refine_triangles, the entry point of convert.h (refiner.h).
#include "refiner.h"

namespace curvify::refine_detail {

// One visit of face f: cut (or flip) its worst failing edge, or, with every edge passing, check
// its centroid and record its deviation. Up to four attempts, as float32 may fail to cut an edge.
void Refiner::process(std::uint32_t f) {
  bool stuck[3] = {false, false, false};  // edges float32 cannot split (this visit)
  for (int attempt = 0; attempt < 4; ++attempt) {
    double s2[3] = {0, 0, 0};
    const FailingEdge worst = worst_failing_edge(f, stuck, s2);
    if (worst.slot >= 0) {
      if (cut_failing_edge(f, worst)) return;
      // float32 cannot split it: accept the edge as it is.
      ++precision_limited_;
      stuck[worst.slot] = true;
      faces_[f].edge_state[worst.slot] = kStuck;
      continue;
    }
    settle(f, std::max({s2[0], s2[1], s2[2]}));
    return;
  }
}

// Measures face f's edges (cached per edge, shared with the neighbour) into s2 and picks the
// edge to cut: slot -1 when none fails.
Refiner::FailingEdge Refiner::worst_failing_edge(std::uint32_t f, const bool stuck[3],
                                                 double s2[3]) {
  Face& x = faces_[f];
  // Edge i joins two faces of one input triangle (it may be flipped; its rank is below the
  // input triangle's own edges).
  auto inner_edge = [&](int i) { return x.nb[i] < kZero && faces_[x.nb[i]].origin == x.origin; };
  FailingEdge worst;
  double worst_s2 = -1;
  std::uint64_t worst_key = 0;
  for (int i = 0; i < 3; ++i) {
    if (x.nb[i] == kZero) continue;
    const std::uint32_t u = x.v[i], v = x.v[(i + 1) % 3];
    bool fails;
    if (x.edge_state[i] != kUnknown) {
      fails = x.edge_state[i] == kFail;
      s2[i] = x.edge_s2[i];
    } else {
      fails = edge_fails(u, v, s2[i]);
      x.edge_state[i] = fails ? kFail : kPass;
      x.edge_s2[i] = float(s2[i]);
      s2[i] = x.edge_s2[i];   // as the cache holds it, so that every visit ranks alike
      if (x.nb[i] < kZero) {  // the neighbour would compute the same
        Face& n = faces_[x.nb[i]];
        const int j = slot_of(n, u, v);
        n.edge_state[j] = x.edge_state[i], n.edge_s2[j] = x.edge_s2[i];
      }
    }
    // Too long (max_edge): the longest such edge. Otherwise the failing edge that deviates
    // most, an edge of the input triangle before an inner one (ties: lower welded key): far
    // from the origin in hyperbolic space this picks the tangential edges, which the
    // exponential map bends, over the radial ones (2.6x fewer triangles than "the longest
    // failing edge" on the floors benchmark scene).
    if (fails && !stuck[i]) {
      const bool too_long = ctx_.too_long(p4_[u], p4_[v]);
      const double score = too_long ? length2(u, v) : s2[i];
      const int rank = too_long ? 2 : inner_edge(i) ? 0 : 1;
      if (rank > worst.rank ||
          (rank == worst.rank &&
           (score > worst_s2 || (score == worst_s2 && edge_key(u, v) < worst_key)))) {
        worst.slot = i, worst.rank = rank;
        worst_s2 = score, worst_key = edge_key(u, v);
      }
    }
  }
  if (worst.slot >= 0 && worst.rank < 2 && x.depth >= kSliverDepth) {
    // A sliver is cut at its longest edge, passing or not. An edge's deviation is measured at
    // its midpoint; an edge bent in an S (its midpoint on the geodesic, its pieces off it:
    // far beyond the injective radius in elliptic space) passes, while a face along it fails
    // at a short edge again and again, each cut leaving a thinner face next to it (the
    // runaway on floors far out in elliptic space).
    const Vec3 &p0 = pos_[x.v[0]], &p1 = pos_[x.v[1]], &p2 = pos_[x.v[2]];
    const Vec3 e[3] = {p1 - p0, p2 - p1, p0 - p2};
    const double l2[3] = {dot(e[0], e[0]), dot(e[1], e[1]), dot(e[2], e[2])};
    const int longest = l2[0] >= l2[1] ? (l2[0] >= l2[2] ? 0 : 2) : (l2[1] >= l2[2] ? 1 : 2);
    if (longest != worst.slot && x.nb[longest] != kZero && !stuck[longest]) {
      const Vec3 n = cross(e[0], e[2]);
      if (dot(n, n) < kSliverHeight2 * l2[longest] * l2[longest]) {
        worst.slot = longest;
        worst.rank = inner_edge(longest) ? 0 : 1;
      }
    }
  }
  return worst;
}

// Removes face f's failing edge worst: cut across the neighbour first, flip, defer to the second
// phase, flip another failing edge, or split. False: float32 cannot split it.
bool Refiner::cut_failing_edge(std::uint32_t f, const FailingEdge& worst) {
  if (split_across_first(f, worst.slot)) {
    queue(f);
    return true;
  }
  if (worst.rank < 2 && flip(f, worst.slot)) return true;
  if (first_phase_ && worst.rank == 0) {
    defer(f);
    return true;
  }
  if (worst.rank < 2) {
    // Another failing edge of the face that a flip removes.
    const Face& x = faces_[f];
    int other[2], n = 0;
    for (int i = 0; i < 3; ++i)
      if (i != worst.slot && x.nb[i] != kZero && x.edge_state[i] == kFail) other[n++] = i;
    if (n == 2 && x.edge_s2[other[1]] > x.edge_s2[other[0]]) std::swap(other[0], other[1]);
    for (int k = 0; k < n; ++k)
      if (flip(f, other[k])) return true;
  }
  return split(f, worst.slot);
}

// Face f's edges all pass (their largest deviation edges_s2): in curved space its centroid must
// pass too, else it is split (the edge whose halves' centroids lie nearest their planes first);
// a face that stays records its deviation.
void Refiner::settle(std::uint32_t f, double edges_s2) {
  const Face& x = faces_[f];
  double dev = edges_s2;
  if (!is_degenerate(x) && ctx_.g != Geometry::euclidean) {
    const double c = ctx_.centroid_s2(pos_[x.v[0]], pos_[x.v[1]], pos_[x.v[2]], p4_[x.v[0]],
                                      p4_[x.v[1]], p4_[x.v[2]]);
    if (c > ctx_.tolerance_s2 && first_phase_) {
      defer(f);
      return;
    }
    if (c > ctx_.tolerance_s2) {
      int order[3] = {0, 1, 2};
      std::sort(order, order + 3, [&](int a, int b) {
        const std::uint32_t a0 = x.v[a], a1 = x.v[(a + 1) % 3];
        return longer(a0, a1, length2(x.v[b], x.v[(b + 1) % 3]),
                      edge_key(x.v[b], x.v[(b + 1) % 3]));
      });
      // First the edge whose midpoint split leaves the halves' centroids nearest their
      // planes (then the rest, longest first, should float32 not split it).
      double best = INFINITY;
      int pick = -1;
      for (const int i : order) {
        const std::uint32_t a = x.v[i], b = x.v[(i + 1) % 3], o = x.v[(i + 2) % 3];
        const Vec3 pm = blend_position(pos_[a], pos_[b], pos_[a], 0.5, 0.0);
        if (pm == pos_[a] || pm == pos_[b]) continue;
        const Point4 p4 = ctx_.port(pm);
        const double h = std::max(ctx_.centroid_s2(pos_[a], pm, pos_[o], p4_[a], p4, p4_[o]),
                                  ctx_.centroid_s2(pm, pos_[b], pos_[o], p4, p4_[b], p4_[o]));
        if (h < best) best = h, pick = i;
      }
      if (pick >= 0) std::rotate(order, std::find(order, order + 3, pick), order + 3);
      for (const int i : order)
        if (split(f, i)) return;
      ++precision_limited_;
    }
    dev = std::max(dev, c);
  }
  faces_[f].dev_s2 = float(dev);
}

// Takes out vertices inside input triangles that refinement no longer needs: after the last
// split a vertex may sit where the triangles around it could be merged and still meet the
// tolerance (bisection places vertices one edge at a time, so a k x k pattern of pieces often
// ends with more inner vertices than it needs). Each removal retriangulates the vertex's ring
// (remove_vertex) or merges the vertex with a neighbour (collapse_edge), and saves two
// triangles. Rounds until none goes, then a flip sweep and again.

RefineResult Refiner::run() {
  check_budget();
  // Rounds: every face, then the faces the previous round touched.
  convert_detail::HugeVector<std::uint32_t> round(faces_.size());
  for (std::uint32_t f = 0; f < faces_.size(); ++f) round[f] = f, faces_[f].queued = 1;
  first_phase_ = true;
  for (;;) {
    while (!round.empty()) {
      next_.clear();
      for (std::size_t i = 0; i < round.size(); ++i) {
        // Memory-bound without (22% of the time on the far floor).
        if (i + kPrefetchFace < round.size()) prefetch_face(round[i + kPrefetchFace]);
        if (i + kPrefetchAround < round.size()) prefetch_around(round[i + kPrefetchAround]);
        const std::uint32_t f = round[i];
        faces_[f].queued = 0;
        process(f);
      }
      std::swap(round, next_);
    }
    if (!first_phase_) break;
    first_phase_ = false;
    // Deferred faces in order, once each (a face may have been deferred several times).
    round.clear();
    for (const std::uint32_t f : deferred_)
      if (!faces_[f].queued) faces_[f].queued = 1, round.push_back(f);
    deferred_ = decltype(deferred_)();  // (`= {}` would keep the capacity)
  }
  // Freed before the peak (output): each holds up to a round of faces.
  round = decltype(round)();
  next_ = decltype(next_)();
  if (compact_) remove_vertices();
  return output();
}

}  // namespace curvify::refine_detail

namespace curvify {

using refine_detail::Refiner;

RefineResult refine_uniform(std::span<const Patch> patches, const RefineParams& params);

RefineResult refine_triangles(std::span<const Patch> patches, const RefineParams& params,
                              Refine mode) {
  if (!(params.radius > 0) || !(params.tolerance > 0))
    throw Error("refinement needs a positive radius and tolerance");
  for (const Patch& p : patches) {
    if (p.indices.size() % 3 != 0)
      throw Error("refinement: a triangle list has " + std::to_string(p.indices.size()) +
                  " indices, not a multiple of 3");
    for (const std::uint32_t i : p.indices)
      if (i >= p.positions.size())
        throw Error("refinement: index " + std::to_string(i) + " is out of range (" +
                    std::to_string(p.positions.size()) + " vertices)");
  }
  if (mode == Refine::uniform) return refine_uniform(patches, params);
  if (mode == Refine::none) {
    RefineResult r;
    r.patches.resize(patches.size());
    for (std::size_t i = 0; i < patches.size(); ++i)
      r.patches[i].indices.assign(patches[i].indices.begin(), patches[i].indices.end());
    return r;
  }
  Refiner refiner(patches, params, mode == Refine::compact);
  return refiner.run();
}

}  // namespace curvify
