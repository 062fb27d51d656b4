// Geodesic segments (Eq. 13, 17), planes (Eq. 18) and distances to them.
#include <algorithm>

#include "internal.h"

namespace curvify {

using detail::is_curved;

Point4 geodesic_lerp(Geometry g, const Point4& p, const Point4& q, double t) {
  if (!is_curved(g)) return {(1.0 - t) * p.v + t * q.v};
  const double L = curvature_sign(g);
  const Vec4 qq = g == Geometry::elliptic && dot4(p.v, q.v) < 0 ? -q.v : q.v;
  const double d = distance(g == Geometry::elliptic ? Geometry::spherical : g, p, {qq});
  // sin((1-t)d) / sin d written as (1-t) sinc((1-t)d) / sinc(d): no 0/0 as d -> 0.
  const double inv = 1.0 / detail::sinc_l(L, d);
  const double a = (1.0 - t) * detail::sinc_l(L, (1.0 - t) * d) * inv;
  const double b = t * detail::sinc_l(L, t * d) * inv;
  return {a * p.v + b * qq};
}

Point4 geodesic_midpoint(Geometry g, const Point4& p, const Point4& q) {
  return geodesic_lerp(g, p, q, 0.5);
}

Vec4 plane_through(Geometry g, const Point4& p, const Point4& a, const Point4& b) {
  // Rows p, a - p, b - p span the same 3-space as p, a, b (so the determinant is the same) and
  // the differences are exact for close points, which keeps small triangles accurate.
  const Vec4 da = a.v - p.v, db = b.v - p.v;
  if (!is_curved(g)) {
    const Vec3 N = normalize(cross(da.xyz(), db.xyz()));
    if (N == Vec3{}) return {};
    return {N.x, N.y, N.z, -dot(N, p.v.xyz())};
  }
  // m = cross4(p, a, b) is the plane as a covector: dot4(m, x) = 0. Eq. 18 multiplies the last
  // column by L, i.e. n = cross4(J p, J a, J b) = det(J) J m = L J m; we return J m (Eq. 18 times
  // L) so that <n, x> = dot4(m, x) vanishes on the plane and n.xyz agrees with the Euclidean
  // (a - p) x (b - p) near the origin in every geometry.
  const Vec4 m = detail::cross4(p.v, da, db);
  const Vec4 n{m.x, m.y, m.z, curvature_sign(g) * m.w};
  const double nn = metric_dot(g, n, n);  // space-like for a plane through points of the space
  if (!(nn > 0)) return {};
  return n / std::sqrt(nn);
}

double point_plane_distance(Geometry g, const Point4& x, const Vec4& plane) {
  if (!is_curved(g)) return dot4(plane, x.v) / length(plane.xyz());
  const double s = metric_dot(g, x.v, plane) / std::sqrt(metric_dot(g, plane, plane));
  // <x, n^> is sin or sinh of the distance from the plane.
  if (g == Geometry::hyperbolic) return std::asinh(s);
  return std::asin(std::clamp(s, -1.0, 1.0));
}

namespace {

// Distance from x to the segment ab on S^3 (a, b not antipodal) or H^3: decompose x in the
// orthonormal frame (a, u) of the segment's 2-plane, u the unit direction at a toward b. The
// foot of the perpendicular is a cos t + u sin t (cosh, sinh); it is the nearest point of the
// segment when t lies in [0, |ab|], otherwise an endpoint is (distance grows monotonically with
// |t - t*| along the geodesic).
double curved_segment_distance(Geometry g, const Vec4& x, const Vec4& a, const Vec4& b) {
  const Point4 pa{a}, pb{b}, px{x};
  const double length_ab = distance(g, pa, pb);
  const Tangent4 u = normalized(g, direction(g, pa, pb));
  if (length_ab > 0 && u.v != Vec4{}) {
    const double L = curvature_sign(g);
    const double along = metric_dot(g, x, u.v);     // sin-like coordinate
    const double toward = L * metric_dot(g, x, a);  // cos-like coordinate (> 0 for hyperbolic)
    const double t =
        L > 0 ? std::atan2(along, toward) : std::atanh(std::clamp(along / toward, -1.0, 1.0));
    if (t >= 0 && t <= length_ab) {
      const Point4 foot{detail::cos_l(L, t) * a + (t * detail::sinc_l(L, t)) * u.v};
      return distance(g, px, foot);
    }
  }
  return std::min(distance(g, px, pa), distance(g, px, pb));
}

}  // namespace

double point_segment_distance(Geometry g, const Point4& x, const Point4& a, const Point4& b) {
  switch (g) {
    case Geometry::euclidean: {
      const Vec3 ab = b.v.xyz() - a.v.xyz(), ax = x.v.xyz() - a.v.xyz();
      const double ll = dot(ab, ab);
      const double t = ll > 0 ? std::clamp(dot(ax, ab) / ll, 0.0, 1.0) : 0.0;
      return length(ax - ab * t);
    }
    case Geometry::elliptic: {
      // The segment is the shorter arc; x and -x are the same point.
      const Vec4 bb = dot4(a.v, b.v) < 0 ? -b.v : b.v;
      return std::min(curved_segment_distance(Geometry::spherical, x.v, a.v, bb),
                      curved_segment_distance(Geometry::spherical, -x.v, a.v, bb));
    }
    case Geometry::spherical:
    case Geometry::hyperbolic:
      break;
  }
  return curved_segment_distance(g, x.v, a.v, b.v);
}

}  // namespace curvify
