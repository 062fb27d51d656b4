// Refine::compact: vertices inside input triangles that the tolerance does not need are taken
// out again by retriangulating their ring, or merged with a neighbour that moves (refiner.h).

#include "refiner.h"

namespace curvify::refine_detail {

void Refiner::remove_vertices() {
  // Rounds: every new vertex, then the ring vertices of the ones removed (their rings changed).
  // The first round takes the vertices in the order of their first face, so that consecutive
  // rings lie close together in memory (in vertex order every ring walk misses the cache).
  convert_detail::HugeVector<std::uint32_t> face_at(pos_.size(), kBoundary);
  convert_detail::HugeVector<std::uint32_t> round, next;
  std::vector<std::uint8_t> listed(pos_.size(), 0);
  auto list = [&](std::uint32_t r) {
    if (r >= original_vertices_ && !listed[r]) listed[r] = 1, next.push_back(r);
  };
  for (std::uint32_t f = 0; f < faces_.size(); ++f)
    for (const std::uint32_t v : faces_[f].v)
      if (face_at[v] == kBoundary) face_at[v] = f, round.push_back(v);
  round.erase(std::remove_if(round.begin(), round.end(),
                             [&](std::uint32_t v) { return v < original_vertices_; }),
              round.end());
  // Rounds until no vertex goes; a vertex that cannot be removed may still be merged with a
  // neighbour (collapse_edge).
  auto rounds = [&] {
    while (!round.empty()) {
      next.clear();
      for (std::size_t i = 0; i < round.size(); ++i) {
        // As in run, on the next vertices' first faces (face_at itself further ahead).
        if (i + 2 * kPrefetchFace < round.size())
          __builtin_prefetch(&face_at[round[i + 2 * kPrefetchFace]]);
        if (i + kPrefetchFace < round.size() && face_at[round[i + kPrefetchFace]] != kBoundary)
          prefetch_face(face_at[round[i + kPrefetchFace]]);
        if (i + kPrefetchAround < round.size() && face_at[round[i + kPrefetchAround]] != kBoundary)
          prefetch_ring(round[i + kPrefetchAround], face_at[round[i + kPrefetchAround]]);
        const std::uint32_t v = round[i];
        listed[v] = 0;
        if (face_at[v] == kBoundary) continue;
        Ring r;
        if (!walk_ring(v, face_at[v], r) ||
            !(remove_vertex(v, r, face_at) || collapse_edge(v, r, face_at)))
          continue;
        for (int k = 0; k < removal_ring_size_; ++k) list(removal_ring_[k]);
      }
      // A vertex listed again after its visit in this round is in `next` twice: its second
      // visit would repeat a failed one (nothing changes in between) or find it gone. On the
      // far floor 21% of the second round.
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      std::swap(round, next);
    }
  };
  for (int sweep = 0;; ++sweep) {
    rounds();
    if (sweep == kFlipSweeps) break;
    // Flips inside input triangles to diagonals that deviate less give the rings of their
    // corners another chance.
    next.clear();
    for (std::uint32_t f = 0; f < faces_.size(); ++f)
      for (int i = 0; i < 3; ++i) {
        if (faces_[f].dead || faces_[f].nb[i] >= kZero || faces_[f].nb[i] < f) continue;
        const std::uint32_t g = faces_[f].nb[i];
        if (!flip(f, i, true)) continue;
        for (const std::uint32_t h : {f, g})
          for (const std::uint32_t v : faces_[h].v) face_at[v] = h, list(v);
        break;
      }
    std::sort(next.begin(), next.end());
    std::swap(round, next);
    if (round.empty()) break;
  }
}

// The ring of `vertex`, walked from first_face; false unless the vertex lies inside one input
// triangle (its one wedge an inside wedge, every face of that origin) and every face around it is
// plain, with at most kMaxRing of them.
bool Refiner::walk_ring(std::uint32_t vertex, std::uint32_t first_face, Ring& r) const {
  int n = 0;
  const std::uint32_t origin = faces_[first_face].origin;
  std::uint32_t wedge = kBoundary, last_w = kBoundary;
  std::uint32_t f = first_face;
  do {
    if (n == kMaxRing) return false;
    const Face& x = faces_[f];
    int k = 0;
    while (k < 3 && x.v[k] != vertex) ++k;
    if (k == 3 || x.origin != origin) return false;
    if (n == 0) {
      wedge = x.w[k];
      if (!is_inside_wedge(wedge)) return false;
    } else if (x.w[k] != wedge || x.w[(k + 1) % 3] != last_w) {
      return false;
    }
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    r.star[n] = f, r.ring[n] = x.v[k1], r.ring_w[n] = x.w[k1];
    r.spoke[n] = x.edge_s2[k];
    r.outer[n] = {x.nb[k1], x.edge_state[k1], x.edge_s2[k1]};
    if (r.outer[n].nb == kZero) return false;
    last_w = x.w[k2];
    ++n;
    f = x.nb[k2];
    if (f >= kZero) return false;
  } while (f != first_face);
  if (n < 3 || last_w != r.ring_w[0]) return false;
  r.n = n, r.origin = origin, r.wedge = wedge;
  return true;
}

// A triangulation of the ring of a vertex to remove (remove_vertex): each diagonal measured once,
// triangles ranked by their edges' deviation, the chosen triangles' centroids measured after.
struct Refiner::RingTriangulation {
  RingTriangulation(const Refiner& refiner, const Ring& r, const Vec3& normal, double area2)
      : rf(refiner), n(r.n), ring(r.ring), normal(normal), area2(area2) {
    for (auto& row : diag)
      for (double& d : row) d = NAN;
  }
  // s2 of diagonal (a, b), a < b (0 for a ring edge: it stays); INFINITY if it fails.
  double diagonal(int a, int b) {
    if (b == a + 1 || (a == 0 && b == n - 1)) return 0.0;
    double& d = diag[a][b];
    if (std::isnan(d)) {
      double s2 = 0;
      d = rf.edge_fails(ring[a], ring[b], s2) ? INFINITY : s2;
    }
    return d;
  }
  static std::uint32_t code(int a, int c, int b) { return std::uint32_t(a | c << 8 | b << 16); }
  // The largest s2 of triangle (a, c, b)'s edges, a < c < b in the ring's orientation;
  // INFINITY if one fails, it holds too little of the ring's area, or it was rejected.
  double triangle(int a, int c, int b) {
    const Vec3 &pa = rf.pos_[ring[a]], &pc = rf.pos_[ring[c]], &pb = rf.pos_[ring[b]];
    if (!(dot(cross(pc - pa, pb - pa), normal) > kMinRemovalShare * area2)) return double(INFINITY);
    for (int k = 0; k < n_rejected; ++k)
      if (rejected[k] == code(a, c, b)) return double(INFINITY);
    const double e = std::max({diagonal(a, c), diagonal(c, b), diagonal(a, b)});
    return e > rf.ctx_.tolerance_s2 ? double(INFINITY) : e;
  }
  double centroid_of(int a, int b, int c) const {
    return rf.ctx_.centroid_s2(rf.pos_[ring[a]], rf.pos_[ring[b]], rf.pos_[ring[c]],
                               rf.p4_[ring[a]], rf.p4_[ring[b]], rf.p4_[ring[c]]);
  }
  // The fan from ring vertex apex (the edge collapse onto it): n - 3 diagonals. False if a
  // triangle or centroid fails.
  bool fan(int apex) {
    n_tris = 0;
    for (int i = 1; i + 1 < n; ++i) {
      const int b = (apex + i) % n, c = (apex + i + 1) % n;
      const int lo = std::min({apex, b, c}), hi = std::max({apex, b, c});
      const int mid = apex + b + c - lo - hi;
      if (!(triangle(lo, mid, hi) <= rf.ctx_.tolerance_s2)) return false;
      tris[n_tris] = {{apex, b, c}};
      centroid[n_tris] = centroid_of(apex, b, c);
      if (centroid[n_tris] > rf.ctx_.tolerance_s2) return false;
      ++n_tris;
    }
    return true;
  }
  // The least max edge deviation triangulation (dynamic programming over the ring polygon),
  // whose triangles' centroids pass; a triangle whose centroid fails is rejected and the
  // programme run again, up to four times. False if none meets the tolerance.
  bool best() {
    double best[kMaxRing][kMaxRing];       // of ring[a..b]
    std::int8_t pick[kMaxRing][kMaxRing];  // its apex
    for (;;) {
      for (int a = 0; a + 1 < n; ++a) best[a][a + 1] = 0;
      for (int len = 2; len < n; ++len)
        for (int a = 0; a + len < n; ++a) {
          const int b = a + len;
          best[a][b] = INFINITY, pick[a][b] = -1;
          for (int c = a + 1; c < b; ++c) {
            const double sub = std::max(best[a][c], best[c][b]);
            if (!(sub < best[a][b])) continue;
            const double cost = std::max(sub, triangle(a, c, b));
            if (cost < best[a][b]) best[a][b] = cost, pick[a][b] = std::int8_t(c);
          }
        }
      if (!(best[0][n - 1] <= rf.ctx_.tolerance_s2)) return false;
      n_tris = 0;
      int stack[kMaxRing][2], top = 0;
      stack[top][0] = 0, stack[top][1] = n - 1, ++top;
      while (top > 0) {
        --top;
        const int a = stack[top][0], b = stack[top][1];
        if (b - a < 2) continue;
        const int c = pick[a][b];
        tris[n_tris++] = {{a, c, b}};
        stack[top][0] = a, stack[top][1] = c, ++top;
        stack[top][0] = c, stack[top][1] = b, ++top;
      }
      int failed = -1;
      for (int t = 0; t < n_tris && failed < 0; ++t) {
        const int a = tris[t].c[0], c = tris[t].c[1], b = tris[t].c[2];
        centroid[t] = centroid_of(a, c, b);
        if (centroid[t] > rf.ctx_.tolerance_s2) failed = t;
      }
      if (failed < 0) return true;
      if (n_rejected == 4) return false;
      rejected[n_rejected++] = code(tris[failed].c[0], tris[failed].c[1], tris[failed].c[2]);
    }
  }

  const Refiner& rf;
  const int n;
  const std::uint32_t* const ring;
  const Vec3 normal;                // of the ring polygon, unit
  const double area2;               // twice its area
  double diag[kMaxRing][kMaxRing];  // NaN: not measured yet
  // Triangles whose centroid was found too far from its plane (rare: the programme ranks by
  // edges alone).
  std::uint32_t rejected[4];
  int n_rejected = 0;
  struct Tri {
    int c[3];
  };
  Tri tris[kMaxRing];  // the triangulation
  double centroid[kMaxRing];
  int n_tris = 0;
};

// Removes `vertex` if it lies inside one input triangle and its ring has a triangulation whose
// every new edge and triangle meets the tolerance (the fan from the nearest ring vertex, else
// the best by max deviation). The ring's own edges stay as they are.
bool Refiner::remove_vertex(std::uint32_t vertex, const Ring& r,
                            convert_detail::HugeVector<std::uint32_t>& face_at) {
  const int n = r.n;
  const std::uint32_t* const ring = r.ring;
  const float* const spoke = r.spoke;
  // A vertex whose every edge deviates more than kMinSpokeShare of the tolerance (about a third
  // of it: s2 grows with the square) has never been removable in the benchmark scenes: its ring's
  // diagonals are longer still. Skipping it saves the diagonals' measurements.
  const int apex = int(std::min_element(spoke, spoke + n) - spoke);  // the nearest ring vertex
  if (!(spoke[apex] < kMinSpokeShare * ctx_.tolerance_s2)) return false;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (ring[a] == ring[b]) return false;

  const Vec3 pv = pos_[vertex];
  Vec3 normal{0, 0, 0};
  for (int a = 0; a < n; ++a)
    normal = normal + cross(pos_[ring[a]] - pv, pos_[ring[(a + 1) % n]] - pv);
  const double area2 = std::sqrt(dot(normal, normal));  // twice the ring's area
  if (!(area2 > 0)) return false;
  RingTriangulation t(*this, r, normal * (1 / area2), area2);
  // First the fan: it is what takes out a vertex that a split placed close to another.
  if (!t.fan(apex) && !t.best()) return false;
  replace_star(vertex, r, t, face_at);
  return true;
}

// The triangulation's faces take the first n - 2 slots of the vertex's star; the last two die.
void Refiner::replace_star(std::uint32_t vertex, const Ring& r, const RingTriangulation& t,
                           convert_detail::HugeVector<std::uint32_t>& face_at) {
  const int n = r.n;
  const std::uint32_t* const star = r.star;
  const std::uint32_t* const ring = r.ring;
  std::int8_t diag_face[kMaxRing][kMaxRing];  // the first new face holding diagonal (a, b)
  std::int8_t diag_slot[kMaxRing][kMaxRing];
  for (auto& row : diag_face)
    for (auto& d : row) d = -1;
  for (int j = 0; j < t.n_tris; ++j) {
    const auto& tri = t.tris[j];
    const std::uint32_t id = star[j];
    Face F{};
    F.origin = r.origin;
    F.touched = 1;
    double dev = 0;
    for (int k = 0; k < 3; ++k) F.v[k] = ring[tri.c[k]], F.w[k] = r.ring_w[tri.c[k]];
    for (int k = 0; k < 3; ++k) {
      int a = tri.c[k], b = tri.c[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      const int ring_edge = b == a + 1 ? a : (a == 0 && b == n - 1) ? n - 1 : -1;
      if (ring_edge >= 0) {
        const Outer& o = r.outer[ring_edge];
        F.nb[k] = o.nb, F.edge_state[k] = o.state, F.edge_s2[k] = o.s2;
        relink(o.nb, ring[a], ring[b], star[ring_edge], id);
      } else {
        F.edge_state[k] = kPass, F.edge_s2[k] = float(t.diag[a][b]);
        if (diag_face[a][b] < 0) {
          diag_face[a][b] = std::int8_t(j), diag_slot[a][b] = std::int8_t(k);
          F.nb[k] = kBoundary;  // linked when the other face comes
        } else {
          const std::uint32_t other = star[diag_face[a][b]];
          F.nb[k] = other;
          faces_[other].nb[diag_slot[a][b]] = id;
        }
      }
      dev = std::max(dev, double(F.edge_s2[k]));
    }
    F.dev_s2 = float(std::max(dev, t.centroid[j]));
    faces_[id] = F;
    for (const std::uint32_t v : F.v) face_at[v] = id;
  }
  for (int j = t.n_tris; j < n; ++j) faces_[star[j]].dead = 1;
  face_at[vertex] = kBoundary;
  new_wedges_[r.wedge - original_wedges_].vertex = kRemovedVertex;
  ++removed_vertices_;
  removal_ring_size_ = n;
  std::copy(ring, ring + n, removal_ring_);
}

// The largest s2 of the fan's spokes and triangle centroids while every one meets the
// tolerance, else INFINITY (also where a triangle holds less than kMinRemovalShare of the ring's
// area, turned over or a sliver, or a spoke is longer than max_edge). The spokes likeliest to
// fail are measured first; which one fails does not change the result. The exponential map keeps
// radial lengths and stretches or shrinks tangential ones, so a spoke bends with its component
// across the line from the origin: ordered by that component's squared length rather than by
// length, the first spoke measured was the failing one in 76% of the failed fans on the far
// floor (47% by length), and 30% fewer spokes were measured. p4: p's ported point if known.
double Refiner::measure_fan(std::uint32_t self, const FanRing& ring, const Vec3& p,
                            const Point4* p4, Fan& fan) const {
  fan.p = p;
  const int nu = ring.n;
  double bend[kMaxMerged];
  const double pp = dot(p, p), inv_pp = pp > 0 ? 1 / pp : 0;
  for (int k = 0; k < nu; ++k) {
    const Vec3 &pa = ring.pos[k], &pb = ring.pos[k + 1 == nu ? 0 : k + 1];
    if (p == pa || !(dot(cross(pa - p, pb - p), ring.normal) > kMinRemovalShare * ring.area2))
      return INFINITY;
    const Vec3 d = pa - p;
    const double dp = dot(d, p);
    bend[k] = std::max(0.0, dot(d, d) - dp * dp * inv_pp);  // >= 0: every step picks a new one
  }
  fan.p4 = p4 ? *p4 : ctx_.port(p);
  double worst = 0;
  for (int j = 0; j < nu; ++j) {
    // The most bent spoke not measured yet (picked, not sorted: most failing fans stop at the
    // first; sorting them all was 6% of Refine::compact's time).
    int k = 0;
    for (int i = 1; i < nu; ++i)
      if (bend[i] > bend[k]) k = i;
    bend[k] = -INFINITY;
    // In edge_fails' order: self's index against the ring vertex's.
    double s2 = 0;
    const bool fails = self < ring.id[k]
                           ? ctx_.segment_fails(p, ring.pos[k], fan.p4, ring.p4[k], s2)
                           : ctx_.segment_fails(ring.pos[k], p, ring.p4[k], fan.p4, s2);
    if (fails) return INFINITY;
    fan.spoke[k] = float(s2);
    worst = std::max(worst, s2);
  }
  for (int k = 0; k < nu; ++k) {
    const int k1 = k + 1 == nu ? 0 : k + 1;
    const double s2 =
        ctx_.centroid_s2(p, ring.pos[k], ring.pos[k1], fan.p4, ring.p4[k], ring.p4[k1]);
    if (s2 > ctx_.tolerance_s2) return INFINITY;
    fan.face[k] = float(s2);
    worst = std::max(worst, s2);
  }
  return worst;
}

// Takes out `vertex` where removal cannot: merges it with an inner ring neighbour w into one
// vertex at a new place, the fan from there over their two rings together (an edge collapse to
// a point of its own). A removal keeps the ring as it is, so a vertex whose ring needs one vertex
// inside, only elsewhere, stays; w moved there frees it. The new place is the first of a few
// candidates whose every new edge and triangle meets the tolerance. w keeps its wedge: inside an
// input triangle the attributes follow from the position (barycentric, see run()).
bool Refiner::collapse_edge(std::uint32_t vertex, const Ring& rv,
                            convert_detail::HugeVector<std::uint32_t>& face_at) {
  const int n = rv.n;
  // Nearest neighbours first (by spoke deviation, stable): the likeliest to go.
  int order[kMaxRing];
  for (int a = 0; a < n; ++a) {
    int j = a;
    for (; j > 0 && rv.spoke[order[j - 1]] > rv.spoke[a]; --j) order[j] = order[j - 1];
    order[j] = a;
    // What walk_ring reads first beyond v's star if ring[a] is tried: the faces across the ring
    // edges at it and its wedge's record.
    if (rv.ring[a] >= original_vertices_ && rv.spoke[a] < kMaxCollapseSpoke * ctx_.tolerance_s2) {
      for (const int i : {a, (a + n - 1) % n})
        if (rv.outer[i].nb < kZero) __builtin_prefetch(&faces_[rv.outer[i].nb]);
      if (rv.ring_w[a] >= original_wedges_)
        __builtin_prefetch(&new_wedges_[rv.ring_w[a] - original_wedges_]);
    }
  }
  for (int oi = 0; oi < n; ++oi) {
    const int a = order[oi];
    const std::uint32_t w = rv.ring[a];
    if (w < original_vertices_) continue;
    if (!(rv.spoke[a] < kMaxCollapseSpoke * ctx_.tolerance_s2)) break;
    Ring rw;  // of the same origin: it starts at a face of v's
    if (!walk_ring(w, rv.star[a], rw)) continue;
    const int m = rw.n;
    int b = 0;  // vertex in w's ring
    while (b < m && rw.ring[b] != vertex) ++b;
    if (b == m || rw.ring[(b + m - 1) % m] != rv.ring[(a + 1) % n] ||
        rw.ring[(b + 1) % m] != rv.ring[(a + n - 1) % n])
      continue;
    // The merged ring: v's ring from after w round to before it, then w's ring from after
    // r[a - 1] round to before r[a + 1]. Merged edge k is the outer edge of face slot[k], and the
    // new face on it takes that slot, so the faces outside keep their links.
    const int nu = n + m - 4;
    FanRing fr;
    fr.n = nu;
    std::uint32_t* const ring = fr.id;
    std::uint32_t ring_w[kMaxMerged], slot[kMaxMerged + 2];
    Outer outer[kMaxMerged];
    for (int k = 0; k < n - 1; ++k)
      ring[k] = rv.ring[(a + 1 + k) % n], ring_w[k] = rv.ring_w[(a + 1 + k) % n];
    for (int k = 0; k < m - 3; ++k)
      ring[n - 1 + k] = rw.ring[(b + 2 + k) % m], ring_w[n - 1 + k] = rw.ring_w[(b + 2 + k) % m];
    for (int k = 0; k < nu; ++k) {
      const bool of_v = k < n - 2;
      const int i = of_v ? (a + 1 + k) % n : (b + 1 + k - (n - 2)) % m;
      slot[k] = of_v ? rv.star[i] : rw.star[i];
      outer[k] = of_v ? rv.outer[i] : rw.outer[i];
    }
    slot[nu] = rv.star[a], slot[nu + 1] = rv.star[(a + n - 1) % n];  // the faces of edge (v, w)
    bool distinct = true;
    for (int i = 0; i < nu && distinct; ++i)
      for (int j = i + 1; j < nu; ++j) distinct = distinct && ring[i] != ring[j];
    if (!distinct) continue;
    for (int k = 0; k < nu; ++k) fr.pos[k] = pos_[ring[k]], fr.p4[k] = p4_[ring[k]];
    const Vec3 pv = pos_[vertex], pw = pos_[w];
    Vec3 normal{0, 0, 0}, centre{0, 0, 0};
    for (int k = 0; k < nu; ++k) {
      normal = normal + cross(fr.pos[k] - pv, fr.pos[k + 1 == nu ? 0 : k + 1] - pv);
      centre = centre + fr.pos[k] * (1.0 / nu);
    }
    fr.area2 = std::sqrt(dot(normal, normal));
    if (!(fr.area2 > 0)) continue;
    fr.normal = normal * (1 / fr.area2);
    // The first candidate that passes: the edge's midpoint, the merged ring's centroid, v's place
    // (w's would be a fan of the removal, which failed), halfway from either end to the
    // centroid, the edge's quarters.
    const Vec3 places[7] = {blend_position(pv, pw, pv, 0.5, 0.0),
                            blend_position(centre, centre, centre, 0.0, 0.0),
                            pv,
                            blend_position(pv, centre, pv, 0.5, 0.0),
                            blend_position(pw, centre, pw, 0.5, 0.0),
                            blend_position(pv, pw, pv, 0.25, 0.0),
                            blend_position(pv, pw, pv, 0.75, 0.0)};
    Fan best;
    bool found = false;
    for (int i = 0; i < 7 && !found; ++i)  // places[2] is v's own place, its point is known
      found =
          measure_fan(w, fr, places[i], i == 2 ? &p4_[vertex] : nullptr, best) <= ctx_.tolerance_s2;
    if (!found) continue;

    // Face k = (w, ring[k], ring[k + 1]) takes slot k; the last two slots die.
    pos_[w] = best.p, p4_[w] = best.p4;
    for (int k = 0; k < nu; ++k) {
      const std::uint32_t id = slot[k];
      const int prev = (k + nu - 1) % nu, nxt = (k + 1) % nu;
      Face F{};
      F.origin = rv.origin;
      F.touched = 1;
      F.v[0] = w, F.v[1] = ring[k], F.v[2] = ring[nxt];
      F.w[0] = rw.wedge, F.w[1] = ring_w[k], F.w[2] = ring_w[nxt];
      F.nb[0] = slot[prev], F.edge_state[0] = kPass, F.edge_s2[0] = best.spoke[k];
      F.nb[1] = outer[k].nb, F.edge_state[1] = outer[k].state, F.edge_s2[1] = outer[k].s2;
      F.nb[2] = slot[nxt], F.edge_state[2] = kPass, F.edge_s2[2] = best.spoke[nxt];
      F.dev_s2 = std::max({best.face[k], F.edge_s2[0], F.edge_s2[1], F.edge_s2[2]});
      faces_[id] = F;
    }
    for (int k = 0; k < nu; ++k) face_at[ring[k]] = slot[k];
    faces_[slot[nu]].dead = 1, faces_[slot[nu + 1]].dead = 1;
    face_at[w] = slot[0];
    face_at[vertex] = kBoundary;
    new_wedges_[rv.wedge - original_wedges_].vertex = kRemovedVertex;
    ++merged_vertices_;
    removal_ring_size_ = nu;
    std::copy(ring, ring + nu, removal_ring_);
    return true;
  }
  return false;
}

}  // namespace curvify::refine_detail
