// Polygon triangulation (lib/io/src/polygon_triangulation.h): exact cases worked out by hand
// and invariants over random polygons.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "polygon_triangulation.h"

namespace curvify::detail {
namespace {

using Polygon2 = std::vector<std::array<double, 2>>;

std::vector<Point3> lift(const Polygon2& polygon, double tilt = 0) {
  std::vector<Point3> corners;
  for (const auto& [x, y] : polygon) corners.push_back({x, y, tilt * x});
  return corners;
}

double signed_area(const Polygon2& p, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  return 0.5 *
         ((p[b][0] - p[a][0]) * (p[c][1] - p[a][1]) - (p[b][1] - p[a][1]) * (p[c][0] - p[a][0]));
}

double polygon_area(const Polygon2& p) {
  double twice = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    twice += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * twice;
}

// Winding number of the polygon around (x, y) (Sunday's crossing rule).
int winding(const Polygon2& p, double x, double y) {
  int w = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    const double side = (b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1]);
    if (a[1] <= y) {
      if (b[1] > y && side > 0) ++w;
    } else if (b[1] <= y && side < 0) {
      --w;
    }
  }
  return w;
}

// A valid triangulation of a simple counter-clockwise polygon: n - 2 counter-clockwise
// triangles inside it whose areas add up to the polygon's.
void expect_valid(const Polygon2& polygon, const std::vector<std::uint32_t>& triangles) {
  ASSERT_EQ(triangles.size(), 3 * (polygon.size() - 2));
  double sum = 0;
  for (std::size_t t = 0; t < triangles.size(); t += 3) {
    const std::uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
    ASSERT_LT(std::max({a, b, c}), polygon.size());
    const double area = signed_area(polygon, a, b, c);
    EXPECT_GT(area, 0) << "triangle " << t / 3;
    sum += area;
    const double cx = (polygon[a][0] + polygon[b][0] + polygon[c][0]) / 3;
    const double cy = (polygon[a][1] + polygon[b][1] + polygon[c][1]) / 3;
    EXPECT_EQ(winding(polygon, cx, cy), 1) << "triangle " << t / 3 << " is outside";
  }
  EXPECT_NEAR(sum, polygon_area(polygon), 1e-9 * std::max(1.0, polygon_area(polygon)));
}

TEST(PolygonTriangulation, TriangleAndConvexPolygonsAreFanned) {
  std::vector<std::uint32_t> triangles;
  const Polygon2 triangle{{0, 0}, {1, 0}, {0, 1}};
  EXPECT_EQ(triangulate_polygon(lift(triangle), triangles).method, PolygonMethod::fan);
  EXPECT_EQ(triangles, (std::vector<std::uint32_t>{0, 1, 2}));

  Polygon2 hexagon;
  for (int i = 0; i < 6; ++i) {
    hexagon.push_back({std::cos(i * std::numbers::pi / 3), std::sin(i * std::numbers::pi / 3)});
  }
  triangles.clear();
  const PolygonTriangulation result = triangulate_polygon(lift(hexagon, 0.7), triangles);
  EXPECT_EQ(result.method, PolygonMethod::fan);
  EXPECT_EQ(result.reason, FallbackReason::none);
  EXPECT_EQ(triangles, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5}));
}

TEST(PolygonTriangulation, ConcaveQuadIsSplitAtItsReflexCorner) {
  // Corner 2 is reflex: only the diagonal 0-2 lies inside.
  const Polygon2 dart{{0, 0}, {2, 1}, {0.5, 0.5}, {1, 2}};
  // Oriented counter-clockwise? The dart above is clockwise-free: check by area sign.
  ASSERT_GT(polygon_area(dart), 0);
  std::vector<std::uint32_t> triangles;
  const PolygonTriangulation result = triangulate_polygon(lift(dart), triangles);
  EXPECT_EQ(result.method, PolygonMethod::quad_split);
  expect_valid(dart, triangles);
  EXPECT_EQ(triangles, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(PolygonTriangulation, NonPlanarQuadTakesTheDelaunayDiagonal) {
  // A long thin rhombus lifted out of plane: the short diagonal (1-3) is the Delaunay one.
  const std::vector<Point3> quad{{-2, 0, 0}, {0, -0.5, 0.3}, {2, 0, 0}, {0, 0.5, 0.3}};
  std::vector<std::uint32_t> triangles;
  EXPECT_EQ(triangulate_polygon(quad, triangles).method, PolygonMethod::quad_split);
  EXPECT_EQ(triangles, (std::vector<std::uint32_t>{1, 2, 3, 1, 3, 0}));
}

TEST(PolygonTriangulation, ConcavePolygonsGoThroughConstrainedDelaunay) {
  const Polygon2 comb{{0, 0}, {3, 0}, {3, 2}, {2.5, 2}, {2.5, 1}, {2, 1},
                      {2, 2}, {1, 2}, {1, 1}, {0.5, 1}, {0.5, 2}, {0, 2}};
  std::vector<std::uint32_t> triangles;
  const PolygonTriangulation result = triangulate_polygon(lift(comb, -0.4), triangles);
  EXPECT_EQ(result.method, PolygonMethod::constrained_delaunay);
  expect_valid(comb, triangles);
}

TEST(PolygonTriangulation, ClockwiseInputKeepsItsOrientation) {
  Polygon2 comb{{0, 0}, {3, 0}, {3, 2}, {2, 1}, {1, 2}, {0, 2}};
  std::reverse(comb.begin(), comb.end());
  std::vector<std::uint32_t> triangles;
  triangulate_polygon(lift(comb), triangles);
  ASSERT_EQ(triangles.size(), 12u);
  for (std::size_t t = 0; t < triangles.size(); t += 3) {
    EXPECT_LT(signed_area(comb, triangles[t], triangles[t + 1], triangles[t + 2]), 0);
  }
}

TEST(PolygonTriangulation, HoleJoinedByABridgeKeepsTheHoleEmpty) {
  // Outer square (ccw) 0..3, bridge 3 -> 4, inner square (cw) 4..7, back over the bridge.
  const Polygon2 keyhole{{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 3},
                         {3, 3}, {3, 1}, {1, 1}, {1, 3}, {0, 4}};
  std::vector<std::uint32_t> triangles;
  const PolygonTriangulation result = triangulate_polygon(lift(keyhole), triangles);
  EXPECT_EQ(result.method, PolygonMethod::constrained_delaunay);
  EXPECT_EQ(result.reason, FallbackReason::none);
  double area = 0;
  for (std::size_t t = 0; t < triangles.size(); t += 3) {
    const double a = signed_area(keyhole, triangles[t], triangles[t + 1], triangles[t + 2]);
    EXPECT_GT(a, 0);
    area += a;
    const double cx =
        (keyhole[triangles[t]][0] + keyhole[triangles[t + 1]][0] + keyhole[triangles[t + 2]][0]) /
        3;
    const double cy =
        (keyhole[triangles[t]][1] + keyhole[triangles[t + 1]][1] + keyhole[triangles[t + 2]][1]) /
        3;
    EXPECT_FALSE(cx > 1 && cx < 3 && cy > 1 && cy < 3) << "triangle in the hole";
  }
  EXPECT_DOUBLE_EQ(area, 16 - 4);
  EXPECT_EQ(triangles.size(), 3u * (keyhole.size() - 2));
}

TEST(PolygonTriangulation, SelfIntersectingPolygonsFallBackKeepingTheVectorArea) {
  // A bow tie with unequal loops has a net area; ear clipping must keep it.
  const Polygon2 bow{{0, 0}, {2, 2}, {2, 0}, {0, 1}, {-1, 1}};
  std::vector<std::uint32_t> triangles;
  const PolygonTriangulation result = triangulate_polygon(lift(bow), triangles);
  EXPECT_EQ(result.reason, FallbackReason::self_intersecting);
  EXPECT_EQ(result.method, PolygonMethod::ear_clipping_fallback);
  ASSERT_EQ(triangles.size(), 9u);
  double sum = 0;
  for (std::size_t t = 0; t < triangles.size(); t += 3) {
    sum += signed_area(bow, triangles[t], triangles[t + 1], triangles[t + 2]);
  }
  // Vector area of the polygon, up to the side the projection chose.
  EXPECT_NEAR(std::abs(sum), std::abs(polygon_area(bow)), 1e-12);
}

TEST(PolygonTriangulation, DegeneratePolygonsAreFanned) {
  std::vector<std::uint32_t> triangles;
  const std::vector<Point3> line{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  const PolygonTriangulation result = triangulate_polygon(line, triangles);
  EXPECT_EQ(result.reason, FallbackReason::degenerate);
  EXPECT_EQ(result.method, PolygonMethod::fan_fallback);
  EXPECT_EQ(triangles.size(), 9u);

  // Two different corners on one projected point (a fold): no CDT, but all triangles.
  triangles.clear();
  const std::vector<Point3> folded{{0, 0, 0}, {2, 0, 0}, {2, 2, 0},
                                   {1, 1, 0}, {1, 1, 1}, {0, 2, 0}};
  const PolygonTriangulation fold = triangulate_polygon(folded, triangles);
  EXPECT_EQ(triangles.size(), 12u);
  EXPECT_NE(fold.reason, FallbackReason::none);
}

TEST(PolygonTriangulation, RepeatedCornersAreMerged) {
  // Square with a repeated corner and a collinear corner: CDT handles both.
  const Polygon2 square{{0, 0}, {1, 0}, {2, 0}, {2, 0}, {2, 2}, {0, 2}};
  std::vector<std::uint32_t> triangles;
  const PolygonTriangulation result = triangulate_polygon(lift(square), triangles);
  EXPECT_EQ(result.reason, FallbackReason::none);
  double area = 0;
  for (std::size_t t = 0; t < triangles.size(); t += 3) {
    area += signed_area(square, triangles[t], triangles[t + 1], triangles[t + 2]);
  }
  EXPECT_DOUBLE_EQ(area, 4);
}

// Random star-shaped polygons (concave, many corners), tilted out of the xy plane.
TEST(PolygonTriangulation, RandomStarPolygonsAreTriangulatedInside) {
  std::mt19937 random(12345);
  std::uniform_real_distribution<double> radius(0.2, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 5 + trial % 60;
    Polygon2 polygon;
    for (int i = 0; i < n; ++i) {
      const double angle = 2 * std::numbers::pi * i / n;
      const double r = radius(random);
      polygon.push_back({r * std::cos(angle), r * std::sin(angle)});
    }
    std::vector<std::uint32_t> triangles;
    const PolygonTriangulation result = triangulate_polygon(lift(polygon, 0.3), triangles);
    EXPECT_EQ(result.reason, FallbackReason::none) << "trial " << trial;
    expect_valid(polygon, triangles);
  }
}

}  // namespace
}  // namespace curvify::detail
