// The metric, projections (Eq. 36), the exponential map at the origin (Eq. 29) and its inverse,
// distances and directions (Eq. 31, 32 with errata 1 and 4 of docs/math.md).
#include <algorithm>
#include <limits>
#include <numbers>

#include "internal.h"

namespace curvify {

using detail::is_curved;
using detail::is_spherical_like;

double metric_dot(Geometry g, const Vec4& a, const Vec4& b) {
  // J = diag(1, 1, 1, L); with L = 0 this is the Euclidean dot of xyz.
  return a.x * b.x + a.y * b.y + a.z * b.z + curvature_sign(g) * a.w * b.w;
}

double metric_norm(Geometry g, const Tangent4& v) {
  return std::sqrt(std::max(0.0, metric_dot(g, v.v, v.v)));
}

Point4 origin() {
  return {{0, 0, 0, 1}};
}

Point4 project_to_geometry(Geometry g, const Vec4& p) {
  switch (g) {
    case Geometry::euclidean: {
      if (p.w == 0) return {{p.x, p.y, p.z, 1.0}};
      return {{p.x / p.w, p.y / p.w, p.z / p.w, 1.0}};
    }
    case Geometry::elliptic:
    case Geometry::spherical: {
      const double n = std::sqrt(dot4(p, p));
      if (n == 0) return origin();
      return {p / n};
    }
    case Geometry::hyperbolic:
      break;
  }
  // Hyperbolic: upper sheet first.
  Vec3 v = p.w < 0 ? -p.xyz() : p.xyz();
  const double w = std::abs(p.w);
  const double r2 = dot(v, v);
  const double k = (w - std::sqrt(r2)) * (w + std::sqrt(r2));  // -<p, p>
  // -<p, p> is a difference of terms ~ w^2, so it is known only to about eps * w^2. Within that
  // the point is already on the hyperboloid and the Eq. 36 scale would only add noise (far from
  // the origin, pure noise); then only w is recomputed.
  const double noise = 8.0 * std::numeric_limits<double>::epsilon() * (w * w + r2);
  if (k > 0 && std::abs(k - 1.0) > noise) v = v / std::sqrt(k);
  return {{v.x, v.y, v.z, std::sqrt(1.0 + dot(v, v))}};
}

Tangent4 project_to_tangent(Geometry g, const Point4& p, const Vec4& v) {
  if (!is_curved(g)) return {{v.x, v.y, v.z, 0.0}};
  const double L = curvature_sign(g);
  return {v - (L * metric_dot(g, p.v, v)) * p.v};
}

Tangent4 normalized(Geometry g, const Tangent4& v) {
  const double n2 = metric_dot(g, v.v, v.v);
  if (!(n2 > 0)) return {};
  return {v.v / std::sqrt(n2)};
}

Point4 exp_map(Geometry g, const Vec3& X) {
  if (!is_curved(g)) return {{X.x, X.y, X.z, 1.0}};
  const detail::ExpCoefficients e = detail::exp_coefficients(g, dot(X, X));
  return {{X.x * e.S, X.y * e.S, X.z * e.S, e.C}};
}

Vec3 log_map(Geometry g, const Point4& p) {
  const Vec3 v = p.v.xyz();
  if (!is_curved(g)) return v / p.v.w;
  const double s = length(v);
  if (s == 0) {
    // The origin, or (spherical) its antipode, where every direction is a shortest geodesic;
    // x is chosen to match translation()'s antipode.
    if (is_spherical_like(g) && p.v.w < 0) return {std::numbers::pi, 0, 0};
    return {};
  }
  // asinh(|xyz|) is better conditioned than acosh(w), atan2 than acos (docs/math.md).
  const double d = is_spherical_like(g) ? std::atan2(s, p.v.w) : std::asinh(s);
  return v * (d / s);
}

double distance(Geometry g, const Point4& p, const Point4& q) {
  switch (g) {
    case Geometry::euclidean:
      return length(q.v.xyz() - p.v.xyz());
    case Geometry::spherical:
      return detail::spherical_distance(p.v, q.v);
    case Geometry::elliptic: {
      // Antipodes are one point: the shorter of the two arcs, 2 atan2(min, max) <= pi / 2.
      const Vec4 dm = p.v - q.v, dp = p.v + q.v;
      const double a = std::sqrt(dot4(dm, dm)), b = std::sqrt(dot4(dp, dp));
      return 2.0 * std::atan2(std::min(a, b), std::max(a, b));
    }
    case Geometry::hyperbolic:
      break;
  }
  // Chord <p - q, p - q> = 4 sinh^2(d / 2): accurate while the points are close. Far apart it
  // cancels (terms ~ cosh^2 of their distances from the origin) while -<p, q> = cosh d does not
  // (exactly qw when p is the origin).
  const Vec4 dm = p.v - q.v;
  const double chord2 = metric_dot(g, dm, dm);
  if (chord2 < 4.0) return 2.0 * std::asinh(0.5 * std::sqrt(std::max(0.0, chord2)));
  return std::acosh(std::max(1.0, -metric_dot(g, p.v, q.v)));
}

Tangent4 direction(Geometry g, const Point4& from, const Point4& to) {
  const Vec4& p = from.v;
  if (!is_curved(g)) return {{to.v.x - p.x, to.v.y - p.y, to.v.z - p.z, 0.0}};
  const Vec4 q = g == Geometry::elliptic && dot4(p, to.v) < 0 ? -to.v : to.v;
  const double L = curvature_sign(g);
  const double c = L * metric_dot(g, p, q);  // cos d or cosh d
  // Eq. 31 numerator q - L <p, q> p (erratum 1: the paper's listing has q - <p, q> p, wrong for
  // hyperbolic). Its rounding error, ~eps |p| from <p, q>, is the same size as the one the
  // stored points already carry (their <p, p> - L), so no rearrangement would do better; from
  // the origin it is exact: (q.xyz, 0).
  return {q - c * p};
}

double attenuation(Geometry g, const Point4& from, const Point4& to) {
  // <dir, dir> = L (1 - <p, q>^2) = |1 - <p, q>^2| (Eq. 32 with erratum 4: the square is on the
  // dot product), i.e. sin^2 d or sinh^2 d; d^2 for Euclidean.
  const Tangent4 dir = direction(g, from, to);
  return metric_dot(g, dir.v, dir.v);
}

Point4 exp_at(Geometry g, const Point4& p, const Tangent4& v) {
  if (!is_curved(g)) return {{p.v.x + v.v.x, p.v.y + v.v.y, p.v.z + v.v.z, p.v.w}};
  const double L = curvature_sign(g);
  const double d = metric_norm(g, v);
  // Eq. 13 / 15 with v = d u: p cos d + u sin d = p cos d + v (sin d / d).
  return {detail::cos_l(L, d) * p.v + detail::sinc_l(L, d) * v.v};
}

}  // namespace curvify
