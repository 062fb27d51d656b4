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
//
// The batched functions run vectorized where the CPU allows (port_simd_kernel.h, the same
// operations in the same order, SLEEF's sin, cos and expm1 for libm's); port_one, the scalar
// loops here, and any CPU without AVX2 use libm.
#include <algorithm>

#include "internal.h"
#include "port_paths.h"
#include "port_simd.h"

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

void port_points_scalar(Geometry g, std::span<const Vec3> positions_curved_units,
                        std::span<Vec4> out) {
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

// The vectorized loops read and write the arrays as plain doubles.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Vec4) == 4 * sizeof(double));

#ifdef CURVIFY_SIMD_PORT
// For the lanes whose direction came out zero: the scalar rule with the lane's own d2 and S
// (which repeats the vector's operations first, so it lands on the same fallback).
void fix_direction(detail::simd::Rule rule, const double* P, const double* E, double d2, double S,
                   double* V) {
  const Vec3 v =
      differential_direction(rule == detail::simd::Rule::normal ? Rule::normal : Rule::tangent,
                             {P[0], P[1], P[2]}, d2, S, {E[0], E[1], E[2]});
  V[0] = v.x, V[1] = v.y, V[2] = v.z;
}

bool cpu_has(detail::PortPath path) {
  __builtin_cpu_init();
  if (path == detail::PortPath::avx2)
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
}
#endif

void port_simd(detail::PortPath path, Geometry g, detail::PortRule rule,
               std::span<const Vec3> positions, std::span<const Vec3> vectors,
               std::span<Vec4> out_points, std::span<Vec4> out_vectors) {
#ifdef CURVIFY_SIMD_PORT
  namespace simd = detail::simd;
  using simd::Curve, simd::PortJob;
  PortJob job;
  job.curve = g == Geometry::euclidean    ? Curve::flat
              : g == Geometry::hyperbolic ? Curve::hyperbolic
                                          : Curve::spherical;
  job.L = curvature_sign(g);
  job.positions = reinterpret_cast<const double*>(positions.data());
  job.out_points = reinterpret_cast<double*>(out_points.data());
  job.n = std::min(positions.size(), out_points.size());
  job.fix = fix_direction;
  if (rule != detail::PortRule::none) {
    job.rule = rule == detail::PortRule::normal ? simd::Rule::normal : simd::Rule::tangent;
    job.vectors = reinterpret_cast<const double*>(vectors.data());
    job.out_vectors = reinterpret_cast<double*>(out_vectors.data());
    job.n = std::min({job.n, vectors.size(), out_vectors.size()});
  }
  if (job.n == 0) return;
  if (path == detail::PortPath::avx512)
    port_avx512(job);
  else
    port_avx2(job);
#else
  (void)path, (void)g, (void)rule, (void)positions, (void)vectors, (void)out_points,
      (void)out_vectors;
#endif
}

Tangent4 port_one(Geometry g, Rule rule, const Vec3& X, const Vec3& E) {
  Vec4 p[1], v[1];
  port_vectors(g, rule, std::span(&X, 1), std::span(&E, 1), p, v);
  return {v[0]};
}

}  // namespace

namespace detail {

bool port_path_supported(PortPath path) {
  if (path == PortPath::scalar) return true;
#ifdef CURVIFY_SIMD_PORT
  static const bool avx2 = cpu_has(PortPath::avx2), avx512 = cpu_has(PortPath::avx512);
  return path == PortPath::avx2 ? avx2 : avx512;
#else
  return false;
#endif
}

PortPath default_port_path() {
  static const PortPath best = port_path_supported(PortPath::avx512) ? PortPath::avx512
                               : port_path_supported(PortPath::avx2) ? PortPath::avx2
                                                                     : PortPath::scalar;
  return best;
}

void port_on(PortPath path, Geometry g, PortRule rule, std::span<const Vec3> positions,
             std::span<const Vec3> vectors, std::span<Vec4> out_points,
             std::span<Vec4> out_vectors) {
  if (path != PortPath::scalar && port_path_supported(path))
    return port_simd(path, g, rule, positions, vectors, out_points, out_vectors);
  if (rule == PortRule::none) return port_points_scalar(g, positions, out_points);
  port_vectors(g, rule == PortRule::normal ? Rule::normal : Rule::tangent, positions, vectors,
               out_points, out_vectors);
}

}  // namespace detail

void port_points(Geometry g, std::span<const Vec3> positions_curved_units, std::span<Vec4> out) {
  detail::port_on(detail::default_port_path(), g, detail::PortRule::none, positions_curved_units,
                  {}, out, {});
}

void port_points_and_normals(Geometry g, std::span<const Vec3> positions,
                             std::span<const Vec3> normals, std::span<Vec4> out_points,
                             std::span<Vec4> out_normals) {
  detail::port_on(detail::default_port_path(), g, detail::PortRule::normal, positions, normals,
                  out_points, out_normals);
}

void port_points_and_tangents(Geometry g, std::span<const Vec3> positions,
                              std::span<const Vec3> tangents, std::span<Vec4> out_points,
                              std::span<Vec4> out_tangents) {
  detail::port_on(detail::default_port_path(), g, detail::PortRule::tangent, positions, tangents,
                  out_points, out_tangents);
}

Tangent4 surface_normal(Geometry g, const Vec3& X, const Vec3& N) {
  return port_one(g, Rule::normal, X, N);
}

Tangent4 surface_tangent(Geometry g, const Vec3& X, const Vec3& T) {
  return port_one(g, Rule::tangent, X, T);
}

}  // namespace curvify
