// Camera: view matrix (Eq. 26 transposed), perspective (Eq. 28 transposed) and its reversed
// [0, 1] form, look-at frame.
#include <array>

#include "internal.h"

namespace curvify {

Mat4 view_matrix(Geometry g, const Isometry& camera) {
  return inverse(g, camera).m;
}

namespace {

// What both perspectives share: x and y divided by the half-field of view's tangent (sx = aspect
// sy), w_clip = -z, and their depth row (0, 0, depth_z, depth_w).
Mat4 projection(double fovy_radians, double aspect, double depth_z, double depth_w) {
  const double sy = std::tan(0.5 * fovy_radians), sx = aspect * sy;
  Mat4 P;
  P(0, 0) = 1.0 / sx;
  P(1, 1) = 1.0 / sy;
  P(2, 2) = depth_z;
  P(2, 3) = depth_w;
  P(3, 2) = -1.0;
  return P;
}

}  // namespace

Mat4 perspective(Geometry g, double fovy_radians, double aspect, double near_curved,
                 double far_curved) {
  const double n = near_curved, f = far_curved;
  // The points at distance n and f on the -z axis are (0, 0, -s(n), c(n)) and (0, 0, -s(f),
  // c(f)) with s = sin, sinh or the identity; a and b send them to depth -1 and +1 after the
  // divide by w_clip = -z.
  double a = 0, b = 0;
  switch (g) {
    case Geometry::euclidean:
      a = -(n + f) / (f - n);
      b = -2.0 * n * f / (f - n);
      break;
    case Geometry::hyperbolic: {
      // sinh(n + f) / sinh(f - n) and sinh(f) / sinh(f - n) with numerator and denominator
      // divided by e^f / 2: sinh overflows past 710 (a far plane of zfar 10000 at R = 2 gave
      // inf / inf = NaN), these forms do not, and expm1 keeps f - n -> 0 exact. As f -> inf
      // they tend to the infinite far plane a = -e^2n, b = -2 sinh(n) e^n.
      const double span = std::expm1(-2.0 * (f - n));  // -(1 - e^-2(f-n)), never 0 for f > n
      a = -std::exp(2.0 * n) * std::expm1(-2.0 * (n + f)) / span;
      b = -2.0 * std::sinh(n) * std::exp(n) * std::expm1(-2.0 * f) / span;
      break;
    }
    case Geometry::elliptic:
    case Geometry::spherical:
      a = -std::sin(n + f) / std::sin(f - n);
      b = -2.0 * std::sin(n) * std::sin(f) / std::sin(f - n);
      break;
  }
  return projection(fovy_radians, aspect, a, b);
}

Mat4 perspective_reversed(Geometry g, double fovy_radians, double aspect, double near_curved,
                          double far_curved) {
  const double n = near_curved, f = far_curved;
  // On the axis, depth = -A + B q(t) with q = c / s (1/t, coth t, cot t); q(n) -> 1, q(f) -> 0:
  // B = 1 / (q(n) - q(f)) = s(n) s(f) / s(f - n), A = B q(f) = s(n) c(f) / s(f - n).
  double A = 0, B = 0;
  switch (g) {
    case Geometry::euclidean:
      A = n / (f - n);
      B = n * f / (f - n);
      break;
    case Geometry::hyperbolic: {
      // Divided by e^f / 2, as in perspective(): finite for any far plane.
      const double span = std::expm1(-2.0 * (f - n));
      B = std::sinh(n) * std::exp(n) * std::expm1(-2.0 * f) / span;
      A = -std::sinh(n) * std::exp(n) * (1.0 + std::exp(-2.0 * f)) / span;
      break;
    }
    case Geometry::elliptic:
    case Geometry::spherical:
      A = std::sin(n) * std::cos(f) / std::sin(f - n);
      B = std::sin(n) * std::sin(f) / std::sin(f - n);
      break;
  }
  return projection(fovy_radians, aspect, A, B);
}

namespace {

// v minus its metric projection on the unit vector e.
Tangent4 reject(Geometry g, const Tangent4& v, const Tangent4& e) {
  return {v.v - metric_dot(g, v.v, e.v) * e.v};
}

}  // namespace

Isometry look_at(Geometry g, const Point4& eye, const Point4& target, const Tangent4& up) {
  // direction() is tangent only to the rounding of the stored points (~eps), which is large
  // relative to a short eye-target distance; project it (Eq. 36, twice, as for up below) so the
  // frame stays orthonormal.
  const Tangent4 dir = project_to_tangent(g, eye, direction(g, eye, target).v);
  const Tangent4 back{-normalized(g, project_to_tangent(g, eye, dir.v)).v};

  // Gram-Schmidt with the metric, each projection twice: one pass leaves a component of size
  // eps |eye|^2 |up| along eye, large relative to a short tangent part. If up is (nearly)
  // parallel to the view direction, fall back to a coordinate axis.
  const std::array<Vec4, 4> candidates = {up.v, Vec4{0, 1, 0, 0}, Vec4{0, 0, 1, 0},
                                          Vec4{1, 0, 0, 0}};
  Tangent4 up_unit{};
  for (const Vec4& c : candidates) {
    const Tangent4 t = project_to_tangent(g, eye, project_to_tangent(g, eye, c).v);
    const double before = metric_norm(g, t);
    const Tangent4 o = project_to_tangent(g, eye, reject(g, reject(g, t, back), back).v);
    if (before > 0 && metric_norm(g, o) > 1e-6 * before) {
      up_unit = normalized(g, o);
      break;
    }
  }

  // right completes the frame: at the origin right = up x back (x = y x z); elsewhere the 4D
  // cross product (Eq. 18) of up, back and eye, orthogonal to all three in the metric.
  Tangent4 right;
  if (detail::is_curved(g)) {
    const Vec4 m = detail::cross4(up_unit.v, back.v, eye.v);
    right = normalized(g, Tangent4{{m.x, m.y, m.z, curvature_sign(g) * m.w}});
  } else {
    const Vec3 r = normalize(cross(up_unit.v.xyz(), back.v.xyz()));
    right = {{r.x, r.y, r.z, 0.0}};
  }

  Isometry C;
  const std::array<Vec4, 4> columns = {right.v, up_unit.v, back.v, eye.v};
  for (int col = 0; col < 4; ++col) {
    C.m(0, col) = columns[col].x;
    C.m(1, col) = columns[col].y;
    C.m(2, col) = columns[col].z;
    C.m(3, col) = columns[col].w;
  }
  return C;
}

}  // namespace curvify
