// The mesh edits of refinement: splits (plain and shared edges), flips, relinking and the
// shared-edge lists (refiner.h).

#include "refiner.h"

namespace curvify::refine_detail {

std::uint32_t Refiner::wedge_between(std::uint32_t w_u, std::uint32_t w_v, std::uint32_t m) {
  for (const WedgePair& s : wedges_seen_)
    if (s.w_u == w_u && s.w_v == w_v) return s.id;
  const std::uint32_t id = original_wedges_ + std::uint32_t(new_wedges_.size());
  new_wedges_.push_back({w_u, w_v, m, split_t_});
  wedge_vertex_.push_back(m);
  wedges_seen_.push_back({w_u, w_v, id});
  return id;
}

void Refiner::link_shared(std::uint32_t f) {
  const Face& x = faces_[f];
  for (int i = 0; i < 3; ++i)
    if (x.nb[i] == kShared) shared_[edge_key(x.v[i], x.v[(i + 1) % 3])].push_back(f);
}

void Refiner::unlink_shared(std::uint32_t f) {
  const Face& x = faces_[f];
  for (int i = 0; i < 3; ++i) {
    if (x.nb[i] != kShared) continue;
    const auto it = shared_.find(edge_key(x.v[i], x.v[(i + 1) % 3]));
    if (it == shared_.end()) continue;
    auto& list = it->second;
    const auto pos = std::find(list.begin(), list.end(), f);
    if (pos != list.end()) list.erase(pos);
    if (list.empty()) shared_.erase(it);
  }
}

// Where to cut edge i (u < v) of face x, as a fraction from u. The midpoint deviation of a
// piece of an edge falls with the square of its length, so an edge that deviates s needs
// k = ceil(sqrt(s / tolerance)) equal pieces; cutting at floor(k / 2) / k leaves pieces that
// need floor(k / 2) and ceil(k / 2), and the edge ends in k pieces instead of the next power
// of two (k = 3 by bisection takes 4 pieces, 16/9 the triangles of a 3 x 3 split). The same
// for the length over max_edge. An estimate only: every piece is measured again.

bool Refiner::split(std::uint32_t f, int i) {
  std::uint32_t u = faces_[f].v[i], v = faces_[f].v[(i + 1) % 3];
  if (u > v) std::swap(u, v);
  // The bisection relinks the faces around the neighbour across the edge, which the round's
  // prefetch did not fetch (prefetch_around: f's neighbours, not theirs): fetched now, behind
  // choose_cut's measurements (their loads were a third of split's own time).
  if (const std::uint32_t g = faces_[f].nb[i]; g < kZero)
    for (const std::uint32_t n : faces_[g].nb)
      if (n < kZero) __builtin_prefetch(&faces_[n]);
  Cut cut;
  if (!choose_cut(faces_[f], i, u, v, cut)) return false;
  split_t_ = cut.t;
  const std::uint32_t m = std::uint32_t(pos_.size());
  pos_.push_back(cut.pm);
  p4_.push_back(cut.p4);
  wedges_seen_.clear();

  if (faces_[f].nb[i] == kShared) {
    bisect_shared(u, v, m);
    check_budget();
    return true;
  }

  // Plain bisection of f and (if any) its neighbour g. For a face (c0, c1, c2) split at edge
  // c0 c1: A = (c0, m, c2) stays in place, B = (m, c1, c2) is new.
  const std::uint32_t g = faces_[f].nb[i];
  const int j = g < kZero ? slot_of(faces_[g], u, v) : -1;
  // A cut inside one input triangle: its wedge blends the triangle's corners directly, so that
  // no other wedge depends on it and remove_vertex may take it out again.
  const std::uint32_t origin = faces_[f].origin;
  const bool inside = g < kZero && faces_[g].origin == origin && has_area_[origin];
  const std::size_t first_new_wedge = new_wedges_.size();
  std::uint32_t halves[2][2];  // [side][0: the half holding the edge's first vertex, 1: second]
  const std::uint32_t sides[2] = {f, g < kZero ? g : kBoundary};
  const int slots[2] = {i, j};
  for (int s = 0; s < 2; ++s) {
    const std::uint32_t x = sides[s];
    if (x == kBoundary) break;
    const int k = slots[s];
    const Face old = faces_[x];
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    // Wedge at u first: the canonical parent order.
    const bool u_first = old.v[k] == u;
    const std::uint32_t mw =
        u_first ? wedge_between(old.w[k], old.w[k1], m) : wedge_between(old.w[k1], old.w[k], m);
    const std::uint32_t b = std::uint32_t(faces_.size());
    Face A = old, B = old;
    A.depth = B.depth = deeper(old.depth);
    A.w[k1] = mw, A.v[k1] = m;
    B.w[k] = mw, B.v[k] = m;
    // A: edges (c0, m) [slot k, across: the other side's half], (m, c2) [slot k1 -> B],
    // (c2, c0) [slot k2, unchanged]. B: (m, c1) [slot k], (c1, c2) [slot k1, old], (c2, m)
    // [slot k2 -> A].
    A.nb[k1] = b, A.edge_state[k] = A.edge_state[k1] = kUnknown;
    B.nb[k2] = x, B.edge_state[k] = B.edge_state[k2] = kUnknown;
    A.nb[k] = B.nb[k] = kBoundary;  // linked below
    B.queued = 0;                   // B is new (A keeps x's place in the queue)
    faces_[x] = A;
    faces_.push_back(B);
    // The old neighbour across (c1, c2) now borders B.
    const std::uint32_t n12 = old.nb[k1];
    if (n12 < kZero) {
      Face& n = faces_[n12];
      const int t = slot_of(n, old.v[k1], old.v[k2]);
      n.nb[t] = b;
    } else if (n12 == kShared) {
      auto& list = shared_[edge_key(old.v[k1], old.v[k2])];
      std::replace(list.begin(), list.end(), x, b);
    }
    // halves[s][0] holds u, halves[s][1] holds v (A holds old.v[k], B old.v[k1]).
    halves[s][0] = old.v[k] == u ? x : b;
    halves[s][1] = old.v[k] == u ? b : x;
    queue(x);
    queue(b);
  }
  if (inside)
    for (std::size_t k = first_new_wedge; k < new_wedges_.size(); ++k)
      new_wedges_[k].parent_u = origin, new_wedges_[k].parent_v = kInsideTriangle;
  // Link the halves across the split edge: the u halves together, the v halves together.
  for (int h = 0; h < 2; ++h) {
    const std::uint32_t a = halves[0][h];
    const std::uint32_t c = sides[1] == kBoundary ? kBoundary : halves[1][h];
    const std::uint32_t end = h == 0 ? u : v;
    const std::uint8_t state = cut.fails[h] ? kFail : kPass;
    const float s2 = float(cut.s2[h]);
    Face& fa = faces_[a];
    const int sa = slot_of(fa, end, m);
    fa.nb[sa] = c;
    fa.edge_state[sa] = state, fa.edge_s2[sa] = s2;
    if (c != kBoundary) {
      Face& fc = faces_[c];
      const int sc = slot_of(fc, end, m);
      fc.nb[sc] = a;
      fc.edge_state[sc] = state, fc.edge_s2[sc] = s2;
    }
  }
  check_budget();
  return true;
}

// Before edge i of face f is split, a face across it whose longest edge is longer and fails
// too is split there first (longest-edge propagation, as in Rivara's bisection).
// Otherwise a face can be cut again and again at a short edge by its neighbours' choices: each
// cut halves its height over its long edge, and such a sliver sequence never meets the
// tolerance (the runaway on duplicated and reversed triangles, whose every edge is shared).
bool Refiner::split_across_first(std::uint32_t f, int i) {
  const std::uint32_t u = faces_[f].v[i], v = faces_[f].v[(i + 1) % 3];
  const double len2 = length2(u, v);
  auto try_face = [&](std::uint32_t g) {
    Face& y = faces_[g];
    if (is_degenerate(y)) return false;
    int longest = -1;
    double best = kLongestEdgeRatio2 * len2;
    for (int k = 0; k < 3; ++k) {
      const double l = length2(y.v[k], y.v[(k + 1) % 3]);
      if (l > best) best = l, longest = k;
    }
    if (longest < 0 || y.edge_state[longest] == kStuck) return false;
    if (y.edge_state[longest] == kUnknown) {
      double s2 = 0;
      const bool fails = edge_fails(y.v[longest], y.v[(longest + 1) % 3], s2);
      y.edge_state[longest] = fails ? kFail : kPass;
      y.edge_s2[longest] = float(s2);
    }
    return y.edge_state[longest] == kFail && split(g, longest);
  };
  const std::uint32_t g = faces_[f].nb[i];
  if (g < kZero) return try_face(g);
  if (g != kShared) return false;
  const auto it = shared_.find(edge_key(u, v));
  if (it == shared_.end()) return false;
  const std::vector<std::uint32_t> list = it->second;
  for (const std::uint32_t e : list)
    if (e != f && try_face(e)) return true;
  return false;
}

// The face across edge (a, b) of a face that was `from` now sees `to` there.
void Refiner::relink(std::uint32_t across, std::uint32_t a, std::uint32_t b, std::uint32_t from,
                     std::uint32_t to) {
  if (across < kZero) {
    Face& n = faces_[across];
    n.nb[slot_of(n, a, b)] = to;
  } else if (across == kShared) {
    auto& list = shared_[edge_key(a, b)];
    std::replace(list.begin(), list.end(), from, to);
  }
}

// Replaces the failing edge i = (a, b) of face f = (a, b, c) and its neighbour g = (b, a, d) by
// the other diagonal (c, d) of their quad, when that deviates strictly less. Bisections leave
// long edges from each new vertex to the opposite corner; three bisections of a triangle and
// one flip are the 1-to-4 split, whose inner edges join edge midpoints. Only inside one input
// triangle (the two faces are coplanar, so the Euclidean surface and its attributes stay
// exactly as they were) and only for a strictly convex quad. Flips strictly decrease the sum of
// the edges' (fixed) deviations, so they cannot cycle.
bool Refiner::flip(std::uint32_t f, int i, bool settled) {
  const std::uint32_t g = faces_[f].nb[i];
  if (g >= kZero || faces_[g].origin != faces_[f].origin) return false;
  const Face x = faces_[f], y = faces_[g];
  const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
  const std::uint32_t a = x.v[i], b = x.v[i1], c = x.v[i2];
  const int j = slot_of(y, a, b);
  const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
  if (y.v[j] != b || y.w[j] != x.w[i1] || y.w[j1] != x.w[i]) return false;
  const std::uint32_t d = y.v[j2];
  if (d == c) return false;
  // Both new triangles hold at least kMinFlipShare of the quad's area: a corner close to the
  // new diagonal would make a sliver whose later split points fall on that corner in float32.
  const Vec3 n = cross(pos_[b] - pos_[a], pos_[c] - pos_[a]);
  const double area_f = dot(n, n), area_g = dot(cross(pos_[a] - pos_[b], pos_[d] - pos_[b]), n);
  const double min_area = kMinFlipShare * (area_f + area_g);
  if (!(dot(cross(pos_[d] - pos_[a], pos_[c] - pos_[a]), n) > min_area) ||
      !(dot(cross(pos_[b] - pos_[d], pos_[c] - pos_[d]), n) > min_area))
    return false;
  double s2 = 0;
  const bool fails = edge_fails(c, d, s2);
  if (!(float(s2) < x.edge_s2[i])) return false;
  // f becomes (a, d, c): edge 0 = g's (a, d), edge 1 = the new (d, c), edge 2 = f's (c, a).
  // g becomes (d, b, c): edge 0 = g's (d, b), edge 1 = f's (b, c), edge 2 = the new (c, d).
  Face F = x, G = y;
  F.depth = G.depth = std::max(x.depth, y.depth);
  F.v[0] = a, F.w[0] = x.w[i], F.v[1] = d, F.w[1] = y.w[j2], F.v[2] = c, F.w[2] = x.w[i2];
  F.nb[0] = y.nb[j1], F.edge_state[0] = y.edge_state[j1], F.edge_s2[0] = y.edge_s2[j1];
  F.nb[1] = g, F.edge_state[1] = fails ? kFail : kPass, F.edge_s2[1] = float(s2);
  F.nb[2] = x.nb[i2], F.edge_state[2] = x.edge_state[i2], F.edge_s2[2] = x.edge_s2[i2];
  G.v[0] = d, G.w[0] = y.w[j2], G.v[1] = b, G.w[1] = x.w[i1], G.v[2] = c, G.w[2] = x.w[i2];
  G.nb[0] = y.nb[j2], G.edge_state[0] = y.edge_state[j2], G.edge_s2[0] = y.edge_s2[j2];
  G.nb[1] = x.nb[i1], G.edge_state[1] = x.edge_state[i1], G.edge_s2[1] = x.edge_s2[i1];
  G.nb[2] = f, G.edge_state[2] = F.edge_state[1], G.edge_s2[2] = F.edge_s2[1];
  if (settled) {
    double dev[2];
    const Face* both[2] = {&F, &G};
    for (int k = 0; k < 2; ++k) {
      const Face& h = *both[k];
      dev[k] = std::max({double(h.edge_s2[0]), double(h.edge_s2[1]), double(h.edge_s2[2]),
                         ctx_.centroid_s2(pos_[h.v[0]], pos_[h.v[1]], pos_[h.v[2]], p4_[h.v[0]],
                                          p4_[h.v[1]], p4_[h.v[2]])});
      if (dev[k] > ctx_.tolerance_s2) return false;
    }
    F.dev_s2 = float(dev[0]), G.dev_s2 = float(dev[1]);
    F.touched = G.touched = 1;
  }
  faces_[f] = F;
  faces_[g] = G;
  relink(F.nb[0], a, d, g, f);
  relink(G.nb[1], b, c, f, g);
  if (!settled) queue(f), queue(g);
  return true;
}

void Refiner::bisect_shared(std::uint32_t u, std::uint32_t v, std::uint32_t m) {
  const auto it = shared_.find(edge_key(u, v));
  if (it == shared_.end()) return;
  std::vector<std::uint32_t> list = it->second;
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
  for (const std::uint32_t e : list) {
    unlink_shared(e);
    const Face old = faces_[e];
    auto mid = [&](std::uint32_t wa, std::uint32_t wb) {
      if (wedge_vertex_[wa] != u) std::swap(wa, wb);
      return wedge_between(wa, wb, m);
    };
    int rep = -1;
    for (int k = 0; k < 3; ++k)
      if (old.v[k] == old.v[(k + 1) % 3]) rep = k;
    Face A = old, B = old;
    A.depth = B.depth = deeper(old.depth);
    std::uint32_t wa[3], wb[3];
    if (rep >= 0) {
      // (c0, c1, c2) with c0, c1 at one position: the face is the segment c1 c2 (and c2 c0);
      // it becomes (c0, c1, m) and (m, m, c2), both still degenerate.
      const int k0 = rep, k1 = (rep + 1) % 3, k2 = (rep + 2) % 3;
      const std::uint32_t m1 = mid(old.w[k1], old.w[k2]), m2 = mid(old.w[k2], old.w[k0]);
      wa[0] = old.w[k0], wa[1] = old.w[k1], wa[2] = m1;
      wb[0] = m2, wb[1] = m1, wb[2] = old.w[k2];
    } else {
      int k = 0;
      while (edge_key(old.v[k], old.v[(k + 1) % 3]) != edge_key(u, v)) ++k;
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const std::uint32_t mw = mid(old.w[k], old.w[k1]);
      wa[0] = old.w[k], wa[1] = mw, wa[2] = old.w[k2];
      wb[0] = mw, wb[1] = old.w[k1], wb[2] = old.w[k2];
    }
    // The two halves keep only shared links: edges touching m are shared between the faces
    // of this split, the others keep their old classification (re-derived by position).
    auto make = [&](Face& x, const std::uint32_t(&w)[3]) {
      for (int k = 0; k < 3; ++k) x.w[k] = w[k], x.v[k] = wedge_vertex_[w[k]];
      for (int k = 0; k < 3; ++k) {
        x.edge_state[k] = kUnknown;
        x.nb[k] = x.v[k] == x.v[(k + 1) % 3] ? kZero : kShared;
      }
    };
    make(A, wa);
    make(B, wb);
    B.queued = 0;
    const std::uint32_t b = std::uint32_t(faces_.size());
    faces_[e] = A;
    faces_.push_back(B);
    // An old plain edge of the face (c1 c2 now in B, c2 c0 in A) keeps its neighbour.
    for (const std::uint32_t x : {e, b}) {
      Face& fx = faces_[x];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a0 = fx.v[k], a1 = fx.v[(k + 1) % 3];
        if (a0 == m || a1 == m || a0 == a1) continue;
        const int ok = slot_of(old, a0, a1);
        if (ok >= 0 && old.nb[ok] < kZero) {
          fx.nb[k] = old.nb[ok];
          fx.edge_state[k] = old.edge_state[ok], fx.edge_s2[k] = old.edge_s2[ok];
          Face& n = faces_[old.nb[ok]];
          n.nb[slot_of(n, a0, a1)] = x;
        }
      }
      link_shared(x);
      queue(x);
    }
  }
}

}  // namespace curvify::refine_detail
