// Where an edge is cut: measured pieces rather than the midpoint alone (refiner.h).

#include "refiner.h"

namespace curvify::refine_detail {

float Refiner::split_fraction(const Face& x, int i, std::uint32_t u, std::uint32_t v) const {
  // Pieces above 64 are cut at the midpoint: counts are capped there before they become ints
  // (a ratio of 1e10 does not fit one).
  auto pieces = [](double k) { return int(std::min(65.0, std::ceil(k * (1 - 1e-6)))); };
  int k = 2;
  if (x.edge_state[i] == kFail) {
    const double ratio = double(x.edge_s2[i]) / ctx_.tolerance_s2;  // ~ (s / tolerance)^2
    if (ratio > 1) k = std::max(k, pieces(std::sqrt(std::sqrt(ratio))));
    if (ctx_.too_long(p4_[u], p4_[v]))
      k = std::max(k, pieces(distance(ctx_.g, p4_[u], p4_[v]) / ctx_.max_edge));
  }
  if (k % 2 == 0 || k > 64) return 0.5f;
  return float(double(k / 2) / k);
}

// The cut of (u, v) at t, measured; false when float32 has no point there between the ends.
bool Refiner::cut_at(std::uint32_t u, std::uint32_t v, float t, Cut& c) const {
  c.t = t;
  c.pm = blend_position(pos_[u], pos_[v], pos_[u], t, 0.0);
  if (c.pm == pos_[u] || c.pm == pos_[v]) return false;
  c.p4 = ctx_.port(c.pm);
  // The pieces in edge_fails' order: the new vertex has the highest index.
  c.fails[0] = ctx_.segment_fails(pos_[u], c.pm, p4_[u], c.p4, c.s2[0]);
  c.fails[1] = ctx_.segment_fails(pos_[v], c.pm, p4_[v], c.p4, c.s2[1]);
  return true;
}

// Where to cut edge i (u < v) of face x, measured rather than assumed: in curved space an
// edge does not bend evenly (far from the origin one half deviates more). An edge that one cut
// can bring within the tolerance (split_fraction says k = 2) is cut where both pieces pass: the
// midpoint when it does, else the point found by bisection on which piece deviates more. An
// edge that needs three pieces is cut at 1/3 or 2/3, whichever leaves the short piece passing
// and the long one bent less.
bool Refiner::choose_cut(const Face& x, int i, std::uint32_t u, std::uint32_t v, Cut& cut) const {
  const float t0 = split_fraction(x, i, u, v);
  if (!cut_at(u, v, t0, cut)) return t0 != 0.5f && cut_at(u, v, 0.5f, cut);
  if (t0 == float(1.0 / 3.0) && x.edge_state[i] == kFail) {
    // Three pieces: the short one at the end where it passes with the longer piece less bent.
    Cut c;
    if (cut_at(u, v, float(2.0 / 3.0), c) &&
        (cut.fails[0] ? !c.fails[1] || c.s2[1] < cut.s2[0] : !c.fails[1] && c.s2[0] < cut.s2[1]))
      cut = c;
    return true;
  }
  if (t0 != 0.5f || !(cut.fails[0] || cut.fails[1]) || x.edge_state[i] != kFail) return true;
  if (ctx_.too_long(p4_[u], p4_[v])) return true;
  // Both pieces failing: no cut helps; one failing: move the cut toward its end.
  if (cut.fails[0] && cut.fails[1]) return true;
  double lo = 0.5, hi = 0.5;
  if (cut.s2[0] > cut.s2[1])
    lo = kMinCut;
  else
    hi = 1 - kMinCut;
  for (int step = 0; step < kCutSteps; ++step) {
    const float t = float(0.5 * (lo + hi));
    Cut c;
    if (!cut_at(u, v, t, c)) break;
    if (!c.fails[0] && !c.fails[1]) {
      cut = c;
      break;
    }
    if (c.fails[0] && c.fails[1]) break;
    (c.s2[0] > c.s2[1] ? hi : lo) = t;
  }
  return true;
}

// Bisects face f at its edge i and the neighbour across it (if plain), or every face of a
// shared edge. Returns false when float32 has no point between the ends.

}  // namespace curvify::refine_detail
