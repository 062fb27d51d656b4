// Helpers shared by the kernel's sources; not part of the public API.
#pragma once

#include <cmath>

#include "curvify/kernel.h"

namespace curvify::detail {

// Below this argument the Taylor series of sin(x)/x is used; its first omitted term,
// x^6 / 5040, is then under 2e-22, far below one ulp of 1.
inline constexpr double kSeriesLimit = 1e-3;

// sin(x) / x for any x, without the 0/0 at x = 0.
inline double sinc(double x) {
  if (std::abs(x) < kSeriesLimit) {
    const double x2 = x * x;
    return 1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0));
  }
  return std::sin(x) / x;
}

// sinh(x) / x for any x, without the 0/0 at x = 0.
inline double sinhc(double x) {
  if (std::abs(x) < kSeriesLimit) {
    const double x2 = x * x;
    return 1.0 + x2 * (1.0 / 6.0) * (1.0 + x2 * (1.0 / 20.0));
  }
  return std::sinh(x) / x;
}

// The curved "sin(x) / x" of a geometry with L = +1 or -1.
inline double sinc_l(double L, double x) {
  return L > 0 ? sinc(x) : sinhc(x);
}
// The curved cosine: cos (L = +1) or cosh (L = -1).
inline double cos_l(double L, double x) {
  return L > 0 ? std::cos(x) : std::cosh(x);
}

// Coefficients of the exponential map at the origin and of the translation to its result, for a
// vector X with |X| = d:  exp(X) = (S X, C),  T(exp(X)) = | I - L K X X^T   S X |
//                                                          | -L S X^T        C   |.
// They come from the half angle h = d / 2, which keeps all three accurate for every d:
// S = sin d / d = sinc(h) cos h, C = cos d = 1 - 2 sin^2 h, and K = S^2 / (1 + C) = sinc(h)^2 / 2
// (Eq. 25 with q = exp(X); the 1 / (1 + qw) singularity of the antipode cancels here).
struct ExpCoefficients {
  double S = 1, C = 1, K = 0.5;
};

inline ExpCoefficients spherical_exp_coefficients(double d2) {
  const double h = 0.5 * std::sqrt(d2);
  const double sh = std::sin(h), ch = std::cos(h);
  const double sc = h < kSeriesLimit ? sinc(h) : sh / h;
  return {sc * ch, 1.0 - 2.0 * sh * sh, 0.5 * sc * sc};
}

inline ExpCoefficients hyperbolic_exp_coefficients(double d2) {
  const double h = 0.5 * std::sqrt(d2);
  // One expm1 gives both sinh h and cosh h without cancellation for small h.
  const double em = std::expm1(h);
  const double inv = 1.0 / (1.0 + em);
  const double sh = 0.5 * (em + em * inv), ch = 0.5 * ((1.0 + em) + inv);
  const double sc = h < kSeriesLimit ? sinhc(h) : sh / h;
  return {sc * ch, 1.0 + 2.0 * sh * sh, 0.5 * sc * sc};
}

inline ExpCoefficients exp_coefficients(Geometry g, double d2) {
  switch (g) {
    case Geometry::elliptic:
    case Geometry::spherical:
      return spherical_exp_coefficients(d2);
    case Geometry::hyperbolic:
      return hyperbolic_exp_coefficients(d2);
    case Geometry::euclidean:
      break;
  }
  return {};
}

inline bool is_curved(Geometry g) {
  return g != Geometry::euclidean;
}
inline bool is_spherical_like(Geometry g) {
  return g == Geometry::elliptic || g == Geometry::spherical;
}

// 3x3 determinant of the rows (a, b, c).
inline double det3(double a0, double a1, double a2, double b0, double b1, double b2, double c0,
                   double c1, double c2) {
  return a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0);
}

// The plain 4D cross product of three rows (Eq. 18 without the metric): the vector m with
// dot4(m, r) = det(r; a; b; c), so dot4(m, a) = dot4(m, b) = dot4(m, c) = 0.
inline Vec4 cross4(const Vec4& a, const Vec4& b, const Vec4& c) {
  return {det3(a.y, a.z, a.w, b.y, b.z, b.w, c.y, c.z, c.w),
          -det3(a.x, a.z, a.w, b.x, b.z, b.w, c.x, c.z, c.w),
          det3(a.x, a.y, a.w, b.x, b.y, b.w, c.x, c.y, c.w),
          -det3(a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z)};
}

// Spherical (S^3, no identification) distance, 2 atan2(|p - q|, |p + q|): the chord form
// 2 asin(|p - q| / 2) made accurate near d = pi as well.
inline double spherical_distance(const Vec4& p, const Vec4& q) {
  const Vec4 dm = p - q, dp = p + q;
  return 2.0 * std::atan2(std::sqrt(dot4(dm, dm)), std::sqrt(dot4(dp, dp)));
}

}  // namespace curvify::detail
