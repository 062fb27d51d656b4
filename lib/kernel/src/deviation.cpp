// The deviation of drawn geodesic triangles from their ideal surface (kernel.h; math.md,
// "Refinement"): the ideal surface is the exponential-map image of the flat triangle; we sample
// each edge midpoint against the geodesic segment and the centroid against the geodesic plane.
//
// The refinement's hot path avoids inverse trigonometric functions: for a unit point m and the
// geodesic through a and b (the 2-plane span(a, b)), write m = P + m_perp with P in the plane;
// then <m_perp, m_perp> = sin^2 d (S) or sinh^2 d (H), d the distance of m from the geodesic
// (<m, m> = L splits into <P, P> + <m_perp, m_perp> and the foot is P normalized). The plane is
// spanned by a and the tangent t = (b - a) + L <b-a, b-a> / 2 a at a, and everything is computed
// from differences of nearby points, which keeps small triangles far from the origin accurate.
// Likewise the plane of a triangle (Eq. 18, the 4D cross product): sin d = <x, n> / |n|.
#include <algorithm>
#include <cmath>

#include "curvify/kernel.h"
#include "internal.h"

namespace curvify {

namespace {

inline double mdot(double L, const Vec4& a, const Vec4& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + L * a.w * b.w;
}

using detail::cross4;

inline double s2_of(Geometry g, double d) {
  const double s = g == Geometry::hyperbolic ? std::sinh(d) : std::sin(std::min(d, M_PI / 2));
  return s * s;
}

}  // namespace

void DeviationMeasure::init() {
  L = curvature_sign(g);
  tolerance_s2 = g == Geometry::euclidean ? 0 : s2_of(g, tolerance);
  if (std::isfinite(max_edge)) {
    if (g == Geometry::euclidean) {
      max_chord2 = max_edge * max_edge;
    } else {
      // <p - q, p - q> = 4 sinh^2(d / 2) (H), |p - q|^2 = 4 sin^2(d / 2) (S).
      const double h = g == Geometry::hyperbolic ? std::sinh(max_edge / 2)
                                                 : std::sin(std::min(max_edge / 2, M_PI / 2));
      max_chord2 = 4 * h * h;
    }
  } else {
    max_chord2 = INFINITY;
  }
}

Point4 DeviationMeasure::port(const Vec3& source) const {
  const Vec3 x = source * inv_radius;
  const double d2 = dot(x, x);
  if (g == Geometry::euclidean) return {{x.x, x.y, x.z, 1.0}};
  double S, C;
  if (d2 < 1e-6) {
    // Series to d^6: the first omitted term is below 1e-21.
    const double l = -L;  // sinh: +, sin: -
    S = 1 + l * d2 / 6 * (1 + l * d2 / 20);
    C = 1 + l * d2 / 2 * (1 + l * d2 / 12);
  } else {
    const double d = std::sqrt(d2);
    if (g == Geometry::hyperbolic) {
      const double em = std::expm1(d);
      const double e = em + 1, inv = 1 / e;
      S = 0.5 * (em + em * inv) / d;  // (e - 1/e) / 2d without cancellation
      C = 0.5 * (e + inv);
    } else {
      S = std::sin(d) / d;
      C = std::cos(d);
    }
  }
  return {{x.x * S, x.y * S, x.z * S, C}};
}

double DeviationMeasure::point_segment_s2(const Point4& m, const Point4& pa,
                                          const Point4& pb) const {
  const Vec4 d = pb.v - pa.v;
  const double dd = mdot(L, d, d);
  const bool near = g == Geometry::hyperbolic || dot4(pa.v, pb.v) > 0;
  if (dd > 0 && near) {
    const Vec4 t = d + pa.v * (L * dd * 0.5);
    const double tt = dd * (1 - L * dd * 0.25);
    const Vec4 x = m.v - pa.v;
    const double alpha = L * mdot(L, x, pa.v), beta = mdot(L, x, t) / tt;
    const double a_coef = 1 + alpha;
    // The foot lies on the segment when its t-to-a ratio is in [0, 1 / (1 - L dd / 2)].
    if (a_coef > 0 && beta >= 0 && beta * (1 - L * dd * 0.5) <= a_coef) {
      const Vec4 perp = x - pa.v * alpha - t * beta;
      return std::max(0.0, mdot(L, perp, perp));
    }
  }
  if (!(dd > 0)) {
    // Coincident ends: the distance to the point.
    const Vec4 x = m.v - pa.v;
    const double chord2 = std::max(0.0, mdot(L, x, x));
    // chord^2 = 4 s2(d / 2); s2(d) = chord^2 (1 - L chord^2 / 4).
    return chord2 * std::max(0.0, 1 - L * chord2 * 0.25);
  }
  return s2_of(g, point_segment_distance(g, m, pa, pb));
}

namespace {

// The largest value of the deviation along an edge, given its samples d1, d2, d3 at t = 1/4,
// 1/2, 3/4: the model d(t) = t (1 - t) q(t), q the quadratic through the three samples (the
// deviation vanishes at the ends), evaluated on a fine grid; never below the largest sample.
double fitted_edge_peak(double d1, double d2, double d3) {
  const double q1 = d1 / 0.1875, q2 = d2 / 0.25, q3 = d3 / 0.1875;
  // q(t) = q2 + (q3 - q1) (t - 1/2) * 2 + (q1 - 2 q2 + q3) (t - 1/2)^2 * 8
  const double b = 2 * (q3 - q1), c = 8 * (q1 - 2 * q2 + q3);
  double best = std::max({d1, d2, d3});
  for (int k = 1; k < 32; ++k) {
    const double t = k / 32.0, u = t - 0.5;
    best = std::max(best, t * (1 - t) * (q2 + b * u + c * u * u));
  }
  return best;
}

}  // namespace

double DeviationMeasure::segment_s2(const Vec3& a, const Vec3& b, const Point4& pa,
                                    const Point4& pb) const {
  if (g == Geometry::euclidean) return 0;
  const double mid = point_segment_s2(port((a + b) * 0.5), pa, pb);
  // Beyond the injective radius of elliptic space (w < 0: more than pi / 2 from the origin) an
  // edge can bend in an S, where the midpoint alone misses the deviation of the halves: there
  // the quarter points are measured too and the fitted peak taken (docs/math.md, "Refinement").
  if (g == Geometry::hyperbolic || (pa.v.w >= 0 && pb.v.w >= 0)) return mid;
  const double q1 = point_segment_s2(port(a + (b - a) * 0.25), pa, pb);
  const double q3 = point_segment_s2(port(a + (b - a) * 0.75), pa, pb);
  const double peak = fitted_edge_peak(std::sqrt(q1), std::sqrt(mid), std::sqrt(q3));
  return std::min(1.0, peak * peak);
}

double DeviationMeasure::centroid_s2(const Vec3& a, const Vec3& b, const Vec3& c, const Point4& pa,
                                     const Point4& pb, const Point4& pc) const {
  if (g == Geometry::euclidean) return 0;
  const Vec4 d1 = pb.v - pa.v, d2 = pc.v - pa.v;
  const Vec4 m = cross4(pa.v, d1, d2);  // dot4(m, y) = 0 on the plane
  const double nn = m.x * m.x + m.y * m.y + m.z * m.z + L * m.w * m.w;
  const bool near = g == Geometry::hyperbolic || (dot4(pa.v, pb.v) > 0 && dot4(pa.v, pc.v) > 0);
  // A plane so degenerate that nn is rounding noise gives nonsense: take the segments then.
  const double scale = dot4(d1, d1) * dot4(d2, d2);
  if (nn > 0 && near && nn > 1e-24 * scale * std::max(1.0, dot4(pa.v, pa.v))) {
    // Signed distances from the plane (sin d, sinh d) of the ideal surface at the centroid and
    // the edge midpoints, and the cubic in barycentric coordinates l that vanishes at the corners
    // and takes them: f = k01 l0 l1 + k12 l1 l2 + k20 l2 l0 + k l0 l1 l2. Its largest value inside
    // is near the stationary point of its quadratic part; with the centroid that catches the
    // peak to within 1% where the centroid alone missed up to 35% of it (docs/math.md).
    const double inv = 1 / std::sqrt(nn);
    auto signed_at = [&](const Vec3& x) { return dot4(m, port(x).v - pa.v) * inv; };
    const double s_c = signed_at((a + b + c) * (1.0 / 3.0));
    const double k01 = 4 * signed_at((a + b) * 0.5), k12 = 4 * signed_at((b + c) * 0.5),
                 k20 = 4 * signed_at((c + a) * 0.5);
    const double k = 27 * s_c - 3 * (k01 + k12 + k20);
    double best = std::abs(s_c);
    // Stationary point of the quadratic part on l0 + l1 + l2 = 1: M l = mu (1, 1, 1) with
    // M = [0 k01 k20; k01 0 k12; k20 k12 0]; solved by Cramer's rule, then scaled to sum 1.
    const double det = 2 * k01 * k12 * k20;
    if (det != 0) {
      const double l0 = k12 * (k01 + k20 - k12), l1 = k20 * (k01 + k12 - k20),
                   l2 = k01 * (k12 + k20 - k01);
      const double sum = l0 + l1 + l2;
      if (sum != 0) {
        const double u0 = l0 / sum, u1 = l1 / sum, u2 = l2 / sum;
        if (u0 >= 0 && u1 >= 0 && u2 >= 0)
          best = std::max(
              best, std::abs(k01 * u0 * u1 + k12 * u1 * u2 + k20 * u2 * u0 + k * u0 * u1 * u2));
      }
    }
    return best * best;
  }
  // Collinear (or coincident) vertices: the drawn triangle is a segment.
  return std::min({segment_s2(a, b, pa, pb), segment_s2(b, c, pb, pc), segment_s2(c, a, pc, pa)});
}

bool DeviationMeasure::too_long(const Point4& pa, const Point4& pb) const {
  if (!std::isfinite(max_chord2)) return false;
  const Vec4 d = pb.v - pa.v;
  double chord2 = g == Geometry::euclidean ? dot(d.xyz(), d.xyz()) : mdot(L, d, d);
  if (g == Geometry::elliptic) {
    const Vec4 e = pb.v + pa.v;
    chord2 = std::min(chord2, dot4(e, e));
  }
  return chord2 > max_chord2;
}

double DeviationMeasure::distance_of(double s2) const {
  if (g == Geometry::euclidean || !(s2 > 0)) return 0;
  return g == Geometry::hyperbolic ? std::asinh(std::sqrt(s2))
                                   : std::asin(std::min(1.0, std::sqrt(s2)));
}

double segment_deviation(Geometry g, double radius, const Vec3& a, const Vec3& b) {
  const DeviationMeasure ctx(g, radius);
  return ctx.segment(a, b, ctx.port(a), ctx.port(b));
}

double triangle_deviation(Geometry g, double radius, const Vec3& a, const Vec3& b, const Vec3& c) {
  const DeviationMeasure ctx(g, radius);
  return ctx.distance_of(ctx.triangle_s2(a, b, c, ctx.port(a), ctx.port(b), ctx.port(c)));
}

}  // namespace curvify
