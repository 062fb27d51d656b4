// Batched porting of vertices (Eq. 29) with their normals or tangents, the converter's hot path.
//
// Per vertex P (curved units, d = |P|), with the half-angle coefficients of
// detail::ExpCoefficients (S = sigma = sin d / d or sinh d / d):
//   p = (S P, C),   v = T(p) (V, 0) = (V - L K P (P . V), -L S (P . V)),
// the closed form of Eq. 25 applied to (V, 0), so no matrix is built per vertex. V is not the
// input vector: the exponential map's differential keeps the radial part a P^ (P^ = P / d,
// a = P^ . N) and scales the perpendicular part by S, so a normal maps by its inverse
// transpose, V = normalize(a P^ + N_perp / S), and a tangent by the differential itself,
// V = normalize(a P^ + S T_perp) (math.md, "Porting"). The normal is computed as
// normalize(a |S| P^ + sign(S) N_perp), the same direction without the division, so that it
// stays defined at S = 0. T(p) is an isometry: a unit V stays unit in the metric and <p, v> = 0.
#include <algorithm>

#include "internal.h"

namespace curvify {

namespace {

template <typename Coefficients>
void port_points_with(Coefficients coefficients, std::span<const Vec3> in, std::span<Vec4> out) {
  const size_t n = std::min(in.size(), out.size());
  for (size_t i = 0; i < n; ++i) {
    const Vec3 P = in[i];
    const detail::ExpCoefficients e = coefficients(dot(P, P));
    out[i] = {P.x * e.S, P.y * e.S, P.z * e.S, e.C};
  }
}

enum class Rule { normal, tangent };

// The unit vector V of the header comment for the input direction E at P; zero for E = 0.
// Both rules are linear in E, with P^ (P^ . E) = P (P . E) / d^2, so one normalization at the
// end does: normal sign(S) E + P (P . E) / d^2 (|S| - sign(S)), tangent S E + P (P . E) / d^2
// (1 - S). Euclidean (S = 1) and P = 0 leave E's direction.
inline Vec3 differential_direction(Rule rule, const Vec3& P, double d2, double S, const Vec3& E) {
  Vec3 v = E;
  if (d2 > 0 && S != 1) {
    const double pe = dot(P, E) / d2;
    if (rule == Rule::normal) {
      const double sign = S < 0 ? -1.0 : 1.0;
      v = E * sign + P * (pe * (std::abs(S) - sign));
    } else {
      v = E * S + P * (pe * (1 - S));
    }
  }
  double vv = dot(v, v);
  if (!(vv > 0) && dot(E, E) > 0) {
    // S = 0 (the antipode) with E along one part only: the other rule's limit of the header.
    const Vec3 radial = P * (dot(P, E) / d2);
    v = rule == Rule::normal ? radial : E - radial;
    if (!(dot(v, v) > 0)) v = E;
    vv = dot(v, v);
  }
  return vv > 0 ? v * (1.0 / std::sqrt(vv)) : v;
}

template <typename Coefficients>
void port_with_vectors(double L, Rule rule, Coefficients coefficients,
                       std::span<const Vec3> positions, std::span<const Vec3> vectors,
                       std::span<Vec4> out_points, std::span<Vec4> out_vectors) {
  const size_t n =
      std::min({positions.size(), vectors.size(), out_points.size(), out_vectors.size()});
  for (size_t i = 0; i < n; ++i) {
    const Vec3 P = positions[i];
    const double d2 = dot(P, P);
    const detail::ExpCoefficients e = coefficients(d2);
    const Vec3 V = differential_direction(rule, P, d2, e.S, vectors[i]);
    const double pv = dot(P, V);
    const double k = L * e.K * pv;
    out_points[i] = {P.x * e.S, P.y * e.S, P.z * e.S, e.C};
    out_vectors[i] = {V.x - k * P.x, V.y - k * P.y, V.z - k * P.z, -L * e.S * pv};
  }
}

const auto spherical = [](double d2) { return detail::spherical_exp_coefficients(d2); };
const auto hyperbolic = [](double d2) { return detail::hyperbolic_exp_coefficients(d2); };
const auto euclidean = [](double) { return detail::ExpCoefficients{1.0, 1.0, 0.0}; };

}  // namespace

void port_points(Geometry g, std::span<const Vec3> positions_curved_units, std::span<Vec4> out) {
  switch (g) {
    case Geometry::euclidean:
      return port_points_with(euclidean, positions_curved_units, out);
    case Geometry::elliptic:
    case Geometry::spherical:
      return port_points_with(spherical, positions_curved_units, out);
    case Geometry::hyperbolic:
      return port_points_with(hyperbolic, positions_curved_units, out);
  }
}

namespace {

void port_vectors(Geometry g, Rule rule, std::span<const Vec3> positions,
                  std::span<const Vec3> vectors, std::span<Vec4> out_points,
                  std::span<Vec4> out_vectors) {
  const double L = curvature_sign(g);
  switch (g) {
    case Geometry::euclidean:
      return port_with_vectors(L, rule, euclidean, positions, vectors, out_points, out_vectors);
    case Geometry::elliptic:
    case Geometry::spherical:
      return port_with_vectors(L, rule, spherical, positions, vectors, out_points, out_vectors);
    case Geometry::hyperbolic:
      return port_with_vectors(L, rule, hyperbolic, positions, vectors, out_points, out_vectors);
  }
}

Tangent4 port_one(Geometry g, Rule rule, const Vec3& X, const Vec3& E) {
  Vec4 p[1], v[1];
  port_vectors(g, rule, std::span(&X, 1), std::span(&E, 1), p, v);
  return {v[0]};
}

}  // namespace

void port_points_and_normals(Geometry g, std::span<const Vec3> positions,
                             std::span<const Vec3> normals, std::span<Vec4> out_points,
                             std::span<Vec4> out_normals) {
  port_vectors(g, Rule::normal, positions, normals, out_points, out_normals);
}

void port_points_and_tangents(Geometry g, std::span<const Vec3> positions,
                              std::span<const Vec3> tangents, std::span<Vec4> out_points,
                              std::span<Vec4> out_tangents) {
  port_vectors(g, Rule::tangent, positions, tangents, out_points, out_tangents);
}

Tangent4 surface_normal(Geometry g, const Vec3& X, const Vec3& N) {
  return port_one(g, Rule::normal, X, N);
}

Tangent4 surface_tangent(Geometry g, const Vec3& X, const Vec3& T) {
  return port_one(g, Rule::tangent, X, T);
}

}  // namespace curvify
