// Shared helpers for the kernel tests: seeded random samples and comparisons.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "curvify/kernel.h"

namespace curvify::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr Geometry kAllGeometries[] = {Geometry::euclidean, Geometry::elliptic,
                                              Geometry::spherical, Geometry::hyperbolic};
inline constexpr int kSamples = 4000;

inline std::string geometry_param_name(const testing::TestParamInfo<Geometry>& info) {
  return std::string(geometry_name(info.param));
}

inline bool curved(Geometry g) {
  return g != Geometry::euclidean;
}

// A fixed-seed generator per test, so failures reproduce.
inline std::mt19937_64 make_rng(uint64_t salt = 0) {
  return std::mt19937_64(0x5eed'c0de + salt);
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double l = length(v);
    if (l > 1e-3) return v / l;
  }
}

// A vector with uniformly random direction and length in [lo, hi].
inline Vec3 random_vec3(std::mt19937_64& rng, double lo, double hi) {
  return random_unit(rng) * uniform(rng, lo, hi);
}

inline Vec4 random_vec4(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return {n(rng), n(rng), n(rng), n(rng)};
}

inline Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Quat q{n(rng), n(rng), n(rng), n(rng)};
  const double l = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  return {q.x / l, q.y / l, q.z / l, q.w / l};
}

// Sampling radius: spherical and elliptic points stay short of the antipode, hyperbolic points
// within a few radii (matrix entries ~ e^d), Euclidean anywhere.
inline double sample_radius(Geometry g) {
  switch (g) {
    case Geometry::euclidean:
      return 5.0;
    case Geometry::elliptic:
    case Geometry::spherical:
      return 3.0;
    case Geometry::hyperbolic:
      return 3.0;
  }
  return 1.0;
}

inline Point4 random_point(Geometry g, std::mt19937_64& rng, double radius) {
  return exp_map(g, random_vec3(rng, 0.0, radius));
}
inline Point4 random_point(Geometry g, std::mt19937_64& rng) {
  return random_point(g, rng, sample_radius(g));
}

inline Tangent4 random_tangent(Geometry g, std::mt19937_64& rng, const Point4& p) {
  return project_to_tangent(g, p, random_vec4(rng));
}

inline Tangent4 random_unit_tangent(Geometry g, std::mt19937_64& rng, const Point4& p) {
  for (;;) {
    const Tangent4 t = normalized(g, random_tangent(g, rng, p));
    if (t.v != Vec4{}) return t;
  }
}

inline Isometry random_isometry(Geometry g, std::mt19937_64& rng, double radius) {
  return translation(g, random_point(g, rng, radius)) * rotation(random_quat(rng));
}

// How far v is from being tangent at p: <p, v> in curved space, v.w in Euclidean space (where
// the xyz dot of a point and a vector means nothing).
inline double tangent_residual(Geometry g, const Point4& p, const Vec4& v) {
  return g == Geometry::euclidean ? v.w : metric_dot(g, p.v, v);
}

inline double max_abs_diff(const Vec4& a, const Vec4& b) {
  return std::max(
      {std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z), std::abs(a.w - b.w)});
}
inline double max_abs_diff(const Vec3& a, const Vec3& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}
inline double max_abs_diff(const Mat4& a, const Mat4& b) {
  double r = 0;
  for (int i = 0; i < 16; ++i) r = std::max(r, std::abs(a.m[i] - b.m[i]));
  return r;
}
inline double max_abs(const Vec4& a) {
  return max_abs_diff(a, Vec4{});
}
inline double max_abs(const Mat4& a) {
  double r = 0;
  for (double x : a.m) r = std::max(r, std::abs(x));
  return r;
}

// Determinant by Gaussian elimination with partial pivoting.
inline double det4(const Mat4& m) {
  double a[4][4];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a[r][c] = m(r, c);
  double det = 1;
  for (int k = 0; k < 4; ++k) {
    int pivot = k;
    for (int r = k + 1; r < 4; ++r)
      if (std::abs(a[r][k]) > std::abs(a[pivot][k])) pivot = r;
    if (a[pivot][k] == 0) return 0;
    if (pivot != k) {
      for (int c = 0; c < 4; ++c) std::swap(a[k][c], a[pivot][c]);
      det = -det;
    }
    det *= a[k][k];
    for (int r = k + 1; r < 4; ++r) {
      const double f = a[r][k] / a[k][k];
      for (int c = k; c < 4; ++c) a[r][c] -= f * a[k][c];
    }
  }
  return det;
}

inline double relative_error(double value, double expected) {
  return std::abs(value - expected) / std::max(std::abs(expected), 1e-300);
}

}  // namespace curvify::test

namespace curvify {
// Readable gtest failure messages.
inline void PrintTo(const Vec3& v, std::ostream* os) {
  *os << "(" << v.x << ", " << v.y << ", " << v.z << ")";
}
inline void PrintTo(const Vec4& v, std::ostream* os) {
  *os << "(" << v.x << ", " << v.y << ", " << v.z << ", " << v.w << ")";
}
inline void PrintTo(Geometry g, std::ostream* os) {
  *os << geometry_name(g);
}
}  // namespace curvify
