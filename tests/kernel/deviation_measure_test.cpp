// The deviation measure (math.md, "Refinement") against a dense reference on random triangles in
// every geometry: the value triangle_deviation reports must be within 2% of the largest deviation
// found on a fine sampling of the triangle, for triangles whose deviation is of the size
// tolerances take (1e-4 to 1e-2 curved units), near the origin, far out, and in elliptic and
// spherical space beyond the injective radius. The reference uses the kernel only: the distance
// of each sampled ideal edge point from the geodesic segment, and of each sampled ideal interior
// point from the geodesic plane.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "curvify/kernel.h"

namespace curvify {
namespace {

struct Triangle {
  Vec3 a, b, c;  // curved units (radius 1)
};

double dense_deviation(Geometry g, const Triangle& t) {
  const Point4 pa = exp_map(g, t.a), pb = exp_map(g, t.b), pc = exp_map(g, t.c);
  const Vec3 x[3] = {t.a, t.b, t.c};
  const Point4 p[3] = {pa, pb, pc};
  double worst = 0;
  for (int e = 0; e < 3; ++e)
    for (int k = 1; k < 64; ++k) {
      const Vec3 q = x[e] + (x[(e + 1) % 3] - x[e]) * (k / 64.0);
      worst = std::max(worst, point_segment_distance(g, exp_map(g, q), p[e], p[(e + 1) % 3]));
    }
  const Vec4 plane = plane_through(g, pa, pb, pc);
  const int n = 40;
  for (int i = 1; i < n; ++i)
    for (int j = 1; i + j < n; ++j) {
      const double u = double(i) / n, v = double(j) / n;
      const Vec3 q = t.a * (1 - u - v) + t.b * u + t.c * v;
      worst = std::max(worst, std::abs(point_plane_distance(g, exp_map(g, q), plane)));
    }
  return worst;
}

// The measure before: edge midpoints and the centroid only.
double midpoint_and_centroid(Geometry g, const Triangle& t) {
  const Point4 pa = exp_map(g, t.a), pb = exp_map(g, t.b), pc = exp_map(g, t.c);
  const Vec3 x[3] = {t.a, t.b, t.c};
  const Point4 p[3] = {pa, pb, pc};
  double worst = 0;
  for (int e = 0; e < 3; ++e)
    worst = std::max(worst, point_segment_distance(g, exp_map(g, (x[e] + x[(e + 1) % 3]) * 0.5),
                                                   p[e], p[(e + 1) % 3]));
  const Vec4 plane = plane_through(g, pa, pb, pc);
  return std::max(worst,
                  std::abs(point_plane_distance(g, exp_map(g, (t.a + t.b + t.c) / 3), plane)));
}

struct Region {
  Geometry g;
  double inner, outer;  // distance of the triangle's centre from the origin
  const char* name;
};

TEST(DeviationMeasure, WithinTwoPercentOfADenseMeasurement) {
  const Region regions[] = {
      {Geometry::hyperbolic, 0, 1, "hyperbolic near"},
      {Geometry::hyperbolic, 1, 5, "hyperbolic far"},
      {Geometry::elliptic, 0, 1.5, "elliptic inside"},
      {Geometry::elliptic, 1.6, 2.8, "elliptic beyond pi/2"},
      {Geometry::spherical, 0, 1.5, "spherical inside"},
      {Geometry::spherical, 1.6, 2.8, "spherical beyond pi/2"},
  };
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal;
  auto unit = [&] {
    const Vec3 v{normal(rng), normal(rng), normal(rng)};
    return v / length(v);
  };
  for (const Region& r : regions) {
    double worst = 1, worst_before = 1, over = 0;
    for (int k = 0; k < 150; ++k) {
      const Vec3 centre = unit() * (r.inner + (r.outer - r.inner) * uniform(rng));
      const double size = 0.3 + 1.2 * uniform(rng);
      Triangle t{centre + unit() * size, centre + unit() * size, centre + unit() * size};
      // Shrink toward the centroid until the deviation is of a tolerance's size.
      const double target = std::pow(10.0, -4 + 2 * uniform(rng));
      for (int step = 0; step < 80 && triangle_deviation(r.g, 1, t.a, t.b, t.c) > target; ++step) {
        const Vec3 m = (t.a + t.b + t.c) / 3;
        t = {m + (t.a - m) * 0.9, m + (t.b - m) * 0.9, m + (t.c - m) * 0.9};
      }
      const double reference = dense_deviation(r.g, t);
      if (!(reference > 1e-12)) continue;
      const double measured = triangle_deviation(r.g, 1, t.a, t.b, t.c);
      worst = std::min(worst, measured / reference);
      over = std::max(over, measured / reference);
      worst_before = std::min(worst_before, midpoint_and_centroid(r.g, t) / reference);
    }
    std::printf(
        "[ measure  ] %-22s worst measured/dense %.4f (largest %.4f); midpoints and centroid only "
        "%.4f\n",
        r.name, worst, over, worst_before);
    EXPECT_GE(worst, 0.98) << r.name;
    EXPECT_LE(over, 1.05) << r.name << ": the measure should not overstate either";
  }
}

}  // namespace
}  // namespace curvify
