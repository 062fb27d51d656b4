// Ground truth worked out by hand: tiny cases with known answers.
//
// Handy exact values: d = ln 2 gives sinh d = 3/4, cosh d = 5/4; cos d = 0.8 gives sin d = 0.6.
#include "test_util.h"

namespace curvify {
namespace {

using test::kPi;
using test::max_abs_diff;

constexpr double kTight = 1e-15;
const double kLn2 = std::log(2.0);
const Point4 kH{{0.75, 0, 0, 1.25}};  // hyperbolic point at distance ln 2 along x
const Point4 kS{{0.6, 0, 0, 0.8}};    // spherical point at distance acos(0.8) along x

TEST(GeometryNames, SignsNamesAndParsing) {
  EXPECT_EQ(curvature_sign(Geometry::euclidean), 0.0);
  EXPECT_EQ(curvature_sign(Geometry::elliptic), 1.0);
  EXPECT_EQ(curvature_sign(Geometry::spherical), 1.0);
  EXPECT_EQ(curvature_sign(Geometry::hyperbolic), -1.0);
  EXPECT_EQ(geometry_name(Geometry::hyperbolic), "hyperbolic");
  EXPECT_EQ(geometry_name(Geometry::elliptic), "elliptic");
  for (Geometry g : test::kAllGeometries) EXPECT_EQ(parse_geometry(geometry_name(g)), g);
  EXPECT_EQ(parse_geometry("Hyperbolic"), std::nullopt);
  EXPECT_EQ(parse_geometry(""), std::nullopt);
  EXPECT_EQ(parse_geometry("sphere"), std::nullopt);
}

TEST(Mat4, ColumnMajorLayoutAndProducts) {
  Mat4 a = Mat4::identity();
  a(0, 3) = 5;  // translation x lives in column 3: m[12]
  EXPECT_EQ(a.m[12], 5);
  EXPECT_EQ(a.m[3], 0);
  const Vec4 v = a * Vec4{1, 2, 3, 1};
  EXPECT_EQ(v, (Vec4{6, 2, 3, 1}));
  Mat4 b;
  for (int i = 0; i < 16; ++i) b.m[i] = i + 1;  // columns (1..4), (5..8), ...
  EXPECT_EQ(b(1, 0), 2);
  EXPECT_EQ(b(0, 1), 5);
  EXPECT_EQ(b.transposed()(0, 1), 2);
  EXPECT_EQ((b * Mat4::identity()).m, b.m);
  EXPECT_EQ((Mat4::identity() * b).m, b.m);
  // (a * b) applies b first: (a * b) e0 = a (b e0) = a (1, 2, 3, 4) = (1 + 20, 2, 3, 4).
  EXPECT_EQ(((a * b) * Vec4{1, 0, 0, 0}), (Vec4{21, 2, 3, 4}));
  EXPECT_EQ((b * Vec4{0, 0, 0, 1}), (Vec4{13, 14, 15, 16}));
}

TEST(Vectors, BasicOperations) {
  EXPECT_EQ(cross(Vec3{1, 0, 0}, Vec3{0, 1, 0}), (Vec3{0, 0, 1}));
  EXPECT_EQ(dot(Vec3{1, 2, 3}, Vec3{4, 5, 6}), 32);
  EXPECT_EQ(length(Vec3{3, 4, 0}), 5);
  EXPECT_EQ(normalize(Vec3{0, 0, 2}), (Vec3{0, 0, 1}));
  EXPECT_EQ(normalize(Vec3{}), (Vec3{}));
  EXPECT_EQ((Vec4{1, 2, 3, 4}.xyz()), (Vec3{1, 2, 3}));
  EXPECT_EQ((2.0 * Vec4{1, 2, 3, 4} - Vec4{1, 1, 1, 1}), (Vec4{1, 3, 5, 7}));
}

TEST(Metric, DotProducts) {
  const Vec4 a{1, 2, 3, 4}, b{5, 6, 7, 8};
  EXPECT_EQ(metric_dot(Geometry::euclidean, a, b), 38);
  EXPECT_EQ(metric_dot(Geometry::spherical, a, b), 70);
  EXPECT_EQ(metric_dot(Geometry::elliptic, a, b), 70);
  EXPECT_EQ(metric_dot(Geometry::hyperbolic, a, b), 6);
  EXPECT_EQ(metric_norm(Geometry::hyperbolic, Tangent4{{0, 3, 0, 0}}), 3);
  EXPECT_EQ(origin().v, (Vec4{0, 0, 0, 1}));
}

TEST(ExpMap, KnownVectors) {
  const Point4 h = exp_map(Geometry::hyperbolic, {kLn2, 0, 0});
  EXPECT_LT(max_abs_diff(h.v, kH.v), kTight);
  const Point4 s = exp_map(Geometry::spherical, {0, 0, kPi / 6});
  EXPECT_LT(max_abs_diff(s.v, Vec4{0, 0, 0.5, std::sqrt(3.0) / 2}), kTight);
  const Point4 s1 = exp_map(Geometry::elliptic, {0.6, 0.8, 0});
  EXPECT_LT(max_abs_diff(s1.v, Vec4{0.6 * std::sin(1.0), 0.8 * std::sin(1.0), 0, std::cos(1.0)}),
            kTight);
  const Point4 quarter = exp_map(Geometry::spherical, {0, kPi / 2, 0});
  EXPECT_LT(max_abs_diff(quarter.v, Vec4{0, 1, 0, 0}), kTight);
  EXPECT_EQ(exp_map(Geometry::euclidean, {1, 2, 3}).v, (Vec4{1, 2, 3, 1}));
  EXPECT_EQ(exp_map(Geometry::hyperbolic, {}).v, origin().v);
  EXPECT_EQ(exp_map(Geometry::spherical, {}).v, origin().v);
}

TEST(LogMap, KnownPoints) {
  EXPECT_LT(max_abs_diff(log_map(Geometry::hyperbolic, kH), Vec3{kLn2, 0, 0}), kTight);
  EXPECT_LT(max_abs_diff(log_map(Geometry::spherical, kS), Vec3{std::acos(0.8), 0, 0}), kTight);
  EXPECT_LT(max_abs_diff(log_map(Geometry::spherical, Point4{{0, -1, 0, 0}}), Vec3{0, -kPi / 2, 0}),
            kTight);
  EXPECT_EQ(log_map(Geometry::euclidean, Point4{{1, 2, 3, 1}}), (Vec3{1, 2, 3}));
  EXPECT_EQ(log_map(Geometry::hyperbolic, origin()), (Vec3{}));
  EXPECT_EQ(log_map(Geometry::spherical, Point4{{0, 0, 0, -1}}), (Vec3{kPi, 0, 0}));
}

TEST(Distance, PointsAtKnownDistances) {
  EXPECT_NEAR(distance(Geometry::hyperbolic, origin(), kH), kLn2, kTight);
  EXPECT_NEAR(distance(Geometry::hyperbolic, kH, origin()), kLn2, kTight);
  EXPECT_NEAR(distance(Geometry::spherical, origin(), Point4{{1, 0, 0, 0}}), kPi / 2, kTight);
  EXPECT_NEAR(distance(Geometry::spherical, origin(), Point4{{0, 0, 0, -1}}), kPi, kTight);
  EXPECT_NEAR(distance(Geometry::elliptic, origin(), Point4{{0, 0, 0, -1}}), 0, kTight);
  const double r = std::sqrt(0.5);
  EXPECT_NEAR(distance(Geometry::spherical, origin(), Point4{{r, 0, 0, r}}), kPi / 4, kTight);
  // Elliptic folds: a point 3 pi / 4 away on S^3 is pi / 4 away in elliptic space.
  EXPECT_NEAR(distance(Geometry::elliptic, origin(), Point4{{r, 0, 0, -r}}), kPi / 4, kTight);
  EXPECT_NEAR(distance(Geometry::spherical, origin(), Point4{{r, 0, 0, -r}}), 3 * kPi / 4, kTight);
  EXPECT_EQ(distance(Geometry::euclidean, Point4{{1, 1, 1, 1}}, Point4{{4, 5, 1, 1}}), 5);
}

TEST(Translation, KnownMatrices) {
  // Hyperbolic: the Lorentz boost along x with cosh = 5/4, sinh = 3/4.
  const Isometry th = translation(Geometry::hyperbolic, kH);
  Mat4 boost = Mat4::identity();
  boost(0, 0) = boost(3, 3) = 1.25;
  boost(0, 3) = boost(3, 0) = 0.75;
  EXPECT_LT(max_abs_diff(th.m, boost), kTight);
  // Spherical: the rotation in the xw-plane taking g to (0.6, 0, 0, 0.8).
  const Isometry ts = translation(Geometry::spherical, kS);
  Mat4 rot = Mat4::identity();
  rot(0, 0) = rot(3, 3) = 0.8;
  rot(0, 3) = 0.6;
  rot(3, 0) = -0.6;
  EXPECT_LT(max_abs_diff(ts.m, rot), kTight);
  // Euclidean: the ordinary translation, column 3.
  const Isometry te = translation(Geometry::euclidean, Point4{{1, 2, 3, 1}});
  Mat4 shift = Mat4::identity();
  shift(0, 3) = 1;
  shift(1, 3) = 2;
  shift(2, 3) = 3;
  EXPECT_EQ(te.m.m, shift.m);
  EXPECT_EQ((te * Point4{{1, 1, 1, 1}}).v, (Vec4{2, 3, 4, 1}));
  EXPECT_EQ((te * Tangent4{{1, 1, 1, 0}}).v, (Vec4{1, 1, 1, 0}));
}

TEST(Translation, TakesOriginToTarget) {
  EXPECT_LT(max_abs_diff((translation(Geometry::hyperbolic, kH) * origin()).v, kH.v), kTight);
  EXPECT_LT(max_abs_diff((translation(Geometry::spherical, kS) * origin()).v, kS.v), kTight);
  const Point4 e{{-2, 0.5, 7, 1}};
  EXPECT_EQ((translation(Geometry::euclidean, e) * origin()).v, e.v);
}

TEST(Transport, KnownVectors) {
  // Along the direction of travel the vector turns with the geodesic; across it, unchanged.
  EXPECT_LT(max_abs_diff(transport_from_origin(Geometry::spherical, kS, {1, 0, 0}).v,
                         Vec4{0.8, 0, 0, -0.6}),
            kTight);
  EXPECT_LT(
      max_abs_diff(transport_from_origin(Geometry::spherical, kS, {0, 1, 0}).v, Vec4{0, 1, 0, 0}),
      kTight);
  EXPECT_LT(max_abs_diff(transport_from_origin(Geometry::hyperbolic, kH, {1, 0, 0}).v,
                         Vec4{1.25, 0, 0, 0.75}),
            kTight);
  EXPECT_EQ(transport_from_origin(Geometry::euclidean, Point4{{5, 5, 5, 1}}, {1, 2, 3}).v,
            (Vec4{1, 2, 3, 0}));
}

TEST(Rotation, QuarterTurnAboutZ) {
  const double h = std::sqrt(0.5);
  const Isometry r = rotation({0, 0, h, h});
  EXPECT_LT(max_abs_diff((r * Tangent4{{1, 0, 0, 0}}).v, Vec4{0, 1, 0, 0}), kTight);
  EXPECT_LT(max_abs_diff((r * Tangent4{{0, 1, 0, 0}}).v, Vec4{-1, 0, 0, 0}), kTight);
  EXPECT_EQ((r * origin()).v, origin().v);
  // Non-unit quaternions are normalized; zero is the identity.
  EXPECT_LT(max_abs_diff(rotation({0, 0, 3, 3}).m, r.m), kTight);
  EXPECT_EQ(rotation({0, 0, 0, 0}).m.m, Mat4::identity().m);
}

TEST(NodeIsometry, PlacesAndRotates) {
  // Radius 2, translation pi along x: curved distance pi / 2, the point (1, 0, 0, 0).
  const double h = std::sqrt(0.5);
  const Isometry n = node_isometry(Geometry::spherical, {kPi, 0, 0}, {0, 0, h, h}, 2.0);
  EXPECT_LT(max_abs_diff((n * origin()).v, Vec4{1, 0, 0, 0}), kTight);
  // Local x turns to y (rotation first), which is across the translation: stays (0, 1, 0, 0).
  EXPECT_LT(max_abs_diff((n * Tangent4{{1, 0, 0, 0}}).v, Vec4{0, 1, 0, 0}), kTight);
  // Local -y turns to x, which at (1, 0, 0, 0) has been carried to -w.
  EXPECT_LT(max_abs_diff((n * Tangent4{{0, -1, 0, 0}}).v, Vec4{0, 0, 0, -1}), kTight);
  const Isometry e = node_isometry(Geometry::euclidean, {2, 4, 6}, {}, 2.0);
  EXPECT_EQ((e * origin()).v, (Vec4{1, 2, 3, 1}));
}

TEST(Inverse, KnownMatrices) {
  const Isometry inv = inverse(Geometry::hyperbolic, translation(Geometry::hyperbolic, kH));
  EXPECT_LT(max_abs_diff((inv * kH).v, origin().v), kTight);
  EXPECT_LT(max_abs_diff(inv.m, translation(Geometry::hyperbolic, Point4{{-0.75, 0, 0, 1.25}}).m),
            kTight);
  const Isometry e = translation(Geometry::euclidean, Point4{{1, 2, 3, 1}}) *
                     rotation({0, 0, std::sqrt(0.5), std::sqrt(0.5)});
  const Isometry ei = inverse(Geometry::euclidean, e);
  EXPECT_LT(max_abs_diff((ei * e).m, Mat4::identity()), kTight);
  EXPECT_LT(max_abs_diff((ei * Point4{{1, 2, 3, 1}}).v, origin().v), kTight);
}

// Depth after the divide of the axis point at geodesic distance t.
double ndc_depth(Geometry g, const Mat4& P, double t) {
  const Vec4 c = P * exp_map(g, {0, 0, -t}).v;
  return c.z / c.w;
}

TEST(Perspective, NearAndFarMapToMinusOneAndOne) {
  for (Geometry g : test::kAllGeometries) {
    SCOPED_TRACE(geometry_name(g));
    const Mat4 P = perspective(g, 1.0, 1.5, 0.1, 2.5);
    EXPECT_NEAR(ndc_depth(g, P, 0.1), -1.0, 1e-14);
    EXPECT_NEAR(ndc_depth(g, P, 2.5), 1.0, 1e-14);
    // Depth increases monotonically in between.
    EXPECT_LT(ndc_depth(g, P, 1.0), ndc_depth(g, P, 1.1));
    EXPECT_GT(ndc_depth(g, P, 1.0), -1.0);
    EXPECT_LT(ndc_depth(g, P, 1.0), 1.0);
    // The top edge of the frustum, at any distance: y_ndc = 1, x_ndc = 0.
    for (double t : {0.3, 1.0, 2.0}) {
      const Vec3 dir{0, std::sin(0.5), -std::cos(0.5)};
      const Vec4 c = P * exp_map(g, dir * t).v;
      EXPECT_NEAR(c.y / c.w, 1.0, 1e-14);
      EXPECT_EQ(c.x, 0.0);
    }
    const Vec3 right{std::sin(0.3), 0, -std::cos(0.3)};
    const Vec4 c = P * exp_map(g, right).v;
    EXPECT_NEAR(c.x / c.w, std::tan(0.3) / (1.5 * std::tan(0.5)), 1e-14);
  }
  // The Euclidean matrix itself, near 1 far 3: a = -2, b = -3; w_clip = -z.
  const Mat4 E = perspective(Geometry::euclidean, kPi / 2, 1.0, 1.0, 3.0);
  EXPECT_NEAR(E(0, 0), 1.0, kTight);
  EXPECT_NEAR(E(1, 1), 1.0, kTight);
  EXPECT_NEAR(E(2, 2), -2.0, kTight);
  EXPECT_NEAR(E(2, 3), -3.0, kTight);
  EXPECT_EQ(E(3, 2), -1.0);
  EXPECT_EQ(E(3, 3), 0.0);
  // Elliptic with the far plane beyond pi / 2 (the whole line of sight) still maps near/far.
  const Mat4 S = perspective(Geometry::elliptic, 1.0, 1.0, 0.05, 3.0);
  EXPECT_NEAR(ndc_depth(Geometry::elliptic, S, 0.05), -1.0, 1e-13);
  EXPECT_NEAR(ndc_depth(Geometry::elliptic, S, 3.0), 1.0, 1e-13);
}

// A hyperbolic far plane far beyond sinh's range (a file camera with zfar 10000 at R = 2 is
// 5000 curved units): the matrix stays finite, still maps near to -1, orders depth, and is the
// infinite-far limit a = -e^2n, b = -2 sinh(n) e^n. The direct sinh forms gave inf / inf = NaN.
TEST(Perspective, HyperbolicFarPlaneBeyondOverflow) {
  const Geometry g = Geometry::hyperbolic;
  for (double far : {800.0, 5000.0, 1e300}) {
    SCOPED_TRACE(far);
    const Mat4 P = perspective(g, 1.0, 1.5, 0.05, far);
    for (double v : P.m) EXPECT_TRUE(std::isfinite(v));
    EXPECT_NEAR(P(2, 2), -std::exp(0.1), 1e-14);
    EXPECT_NEAR(P(2, 3), -2 * std::sinh(0.05) * std::exp(0.05), 1e-15);
    EXPECT_NEAR(ndc_depth(g, P, 0.05), -1.0, 1e-14);
    EXPECT_LT(ndc_depth(g, P, 1.0), ndc_depth(g, P, 2.0));
    EXPECT_LT(ndc_depth(g, P, 2.0), 1.0);
  }
  // Near and far close together and moderately far out: the same matrix as the sinh forms.
  for (auto [n, f] : {std::pair{0.1, 0.1 + 1e-9}, std::pair{0.5, 0.7}, std::pair{3.0, 40.0}}) {
    SCOPED_TRACE(f);
    const Mat4 P = perspective(g, 1.0, 1.0, n, f);
    const double a = -std::sinh(n + f) / std::sinh(f - n);
    const double b = -2.0 * std::sinh(n) * std::sinh(f) / std::sinh(f - n);
    EXPECT_NEAR(P(2, 2) / a, 1.0, f - n < 1e-6 ? 1e-6 : 1e-13);
    EXPECT_NEAR(P(2, 3) / b, 1.0, f - n < 1e-6 ? 1e-6 : 1e-13);
  }
}

// The reversed [0, 1] form: near at 1, far at 0, decreasing in between; the same clip x, y, w
// as perspective(); hyperbolic: finite past sinh's range and, at 12 curvature radii on the axis,
// distances 1e-6 apart still get different float depths (the standard form: the same one).
TEST(Perspective, ReversedMapsNearToOneAndFarToZero) {
  auto depth = [](Geometry g, const Mat4& P, double t) {
    const Vec4 c = P * exp_map(g, {0, 0, -t}).v;
    return c.z / c.w;
  };
  for (Geometry g : test::kAllGeometries) {
    SCOPED_TRACE(geometry_name(g));
    const Mat4 P = perspective_reversed(g, 1.0, 1.5, 0.1, 2.5);
    const Mat4 S = perspective(g, 1.0, 1.5, 0.1, 2.5);
    EXPECT_NEAR(depth(g, P, 0.1), 1.0, 1e-14);
    EXPECT_NEAR(depth(g, P, 2.5), 0.0, 1e-14);
    EXPECT_GT(depth(g, P, 1.0), depth(g, P, 1.1));
    for (int i : {0, 1}) EXPECT_EQ(P(i, i), S(i, i));
    EXPECT_EQ(P(3, 2), -1.0);
    EXPECT_EQ(P(3, 3), 0.0);
  }
  const Geometry h = Geometry::hyperbolic;
  for (double far : {800.0, 1e300}) {
    const Mat4 P = perspective_reversed(h, 1.0, 1.0, 0.01, far);
    for (double v : P.m) EXPECT_TRUE(std::isfinite(v)) << far;
    EXPECT_NEAR(depth(h, P, 0.01), 1.0, 1e-13);
  }
  const Mat4 P = perspective_reversed(h, 1.0, 1.0, 0.01, 1e300);
  const Mat4 S = perspective(h, 1.0, 1.0, 0.01, 1e300);
  auto window_depth = [&](const Mat4& M, double t, bool reversed) {
    const float d = float(depth(h, M, t));
    return reversed ? d : 0.5f * d + 0.5f;
  };
  EXPECT_NE(window_depth(P, 12.0, true), window_depth(P, 12.0 + 1e-6, true));
  EXPECT_EQ(window_depth(S, 12.0, false), window_depth(S, 12.0 + 1e-6, false));
}

TEST(Plane, ThroughThreeKnownPoints) {
  // The coordinate plane z = 0 through g and two points on the x and y axes.
  const Vec4 ns = plane_through(Geometry::spherical, origin(), {{1, 0, 0, 0}}, {{0, 1, 0, 0}});
  EXPECT_LT(max_abs_diff(ns, Vec4{0, 0, 1, 0}), kTight);
  const Vec4 nh = plane_through(Geometry::hyperbolic, origin(), kH, {{0, 0.75, 0, 1.25}});
  EXPECT_LT(max_abs_diff(nh, Vec4{0, 0, 1, 0}), kTight);
  // Reversed order flips the side.
  const Vec4 nr = plane_through(Geometry::hyperbolic, origin(), {{0, 0.75, 0, 1.25}}, kH);
  EXPECT_LT(max_abs_diff(nr, Vec4{0, 0, -1, 0}), kTight);
  // Euclidean z = 1: n = (0, 0, 1, -1), dot4(n, (x, y, 1, 1)) = 0.
  const Vec4 ne =
      plane_through(Geometry::euclidean, {{0, 0, 1, 1}}, {{1, 0, 1, 1}}, {{0, 1, 1, 1}});
  EXPECT_LT(max_abs_diff(ne, Vec4{0, 0, 1, -1}), kTight);
  // A tilted spherical plane: (a - p) x (b - p) = (1, 0, 0) x (0, 0.6, 0.8) = (0, -0.8, 0.6).
  const Vec4 nt = plane_through(Geometry::spherical, origin(), {{1, 0, 0, 0}}, {{0, 0.6, 0.8, 0}});
  EXPECT_LT(max_abs_diff(nt, Vec4{0, -0.8, 0.6, 0}), kTight);
  // Collinear points: no plane.
  EXPECT_EQ(plane_through(Geometry::spherical, origin(), kS, {{-0.6, 0, 0, 0.8}}), Vec4{});
}

TEST(Plane, KnownPointDistances) {
  const Vec4 z{0, 0, 1, 0};
  // exp((0.2, 0, 0.3)) has z = sin(d) 0.3 / d, which is the sine of its distance from z = 0.
  const double d = std::hypot(0.2, 0.3);
  EXPECT_NEAR(
      point_plane_distance(Geometry::spherical, exp_map(Geometry::spherical, {0.2, 0, 0.3}), z),
      std::asin(std::sin(d) * 0.3 / d), kTight);
  EXPECT_NEAR(
      point_plane_distance(Geometry::hyperbolic, exp_map(Geometry::hyperbolic, {0, 0, 0.3}), z),
      0.3, kTight);
  EXPECT_NEAR(
      point_plane_distance(Geometry::hyperbolic, exp_map(Geometry::hyperbolic, {0, 0, -0.3}), z),
      -0.3, kTight);
  EXPECT_NEAR(
      point_plane_distance(Geometry::spherical, exp_map(Geometry::spherical, {0, 0, 1.2}), 3.0 * z),
      1.2, 1e-14);
  EXPECT_NEAR(point_plane_distance(Geometry::euclidean, {{5, 6, 3, 1}}, {0, 0, 2, -2}), 2.0,
              kTight);
}

TEST(Segment, KnownDistances) {
  const Geometry h = Geometry::hyperbolic;
  const Point4 a = origin(), b = exp_map(h, {1, 0, 0});
  // Interior: 0.2 across from the segment's point at 0.5.
  const Point4 x = translation(h, exp_map(h, {0.5, 0, 0})) * exp_map(h, {0, 0.2, 0});
  EXPECT_NEAR(point_segment_distance(h, x, a, b), 0.2, 1e-15);
  // Beyond either endpoint, on the line.
  EXPECT_NEAR(point_segment_distance(h, exp_map(h, {-0.4, 0, 0}), a, b), 0.4, 1e-15);
  EXPECT_NEAR(point_segment_distance(h, exp_map(h, {1.3, 0, 0}), a, b), 0.3, 1e-15);
  // Off an endpoint to the side: the endpoint is the nearest point.
  const Point4 y = exp_map(h, {-0.3, 0.4, 0});
  EXPECT_NEAR(point_segment_distance(h, y, a, b), 0.5, 1e-15);
  EXPECT_NEAR(
      point_segment_distance(Geometry::euclidean, {{0.5, 2, 0, 1}}, origin(), {{1, 0, 0, 1}}), 2.0,
      kTight);
  EXPECT_NEAR(point_segment_distance(Geometry::euclidean, {{4, 4, 0, 1}}, origin(), {{1, 0, 0, 1}}),
              5.0, kTight);
}

TEST(Direction, KnownVectors) {
  // Hyperbolic (erratum 1): q - L <p, q> p = q + <p, q> p = (0.75, 0, 0, 1.25) - 1.25 g.
  EXPECT_LT(max_abs_diff(direction(Geometry::hyperbolic, origin(), kH).v, Vec4{0.75, 0, 0, 0}),
            kTight);
  EXPECT_LT(max_abs_diff(direction(Geometry::spherical, origin(), kS).v, Vec4{0.6, 0, 0, 0}),
            kTight);
  // At kS toward g: g - 0.8 kS = (-0.48, 0, 0, 0.36), tangent at kS with length 0.6.
  EXPECT_LT(max_abs_diff(direction(Geometry::spherical, kS, origin()).v, Vec4{-0.48, 0, 0, 0.36}),
            kTight);
  EXPECT_EQ(direction(Geometry::euclidean, {{1, 2, 3, 1}}, {{2, 2, 5, 1}}).v, (Vec4{1, 0, 2, 0}));
}

TEST(Attenuation, KnownValues) {
  // Erratum 4: |1 - <p, q>^2|, not |1 - <p, q>|^2 (which would give 5.0625 and 0.04 here).
  EXPECT_NEAR(attenuation(Geometry::hyperbolic, origin(), kH), 0.5625, kTight);
  EXPECT_NEAR(attenuation(Geometry::spherical, origin(), kS), 0.36, kTight);
  EXPECT_NEAR(attenuation(Geometry::spherical, origin(), {{1, 0, 0, 0}}), 1.0, kTight);
  EXPECT_EQ(attenuation(Geometry::euclidean, {{0, 0, 0, 1}}, {{3, 4, 0, 1}}), 25.0);
  EXPECT_NEAR(field_strength(Geometry::hyperbolic, origin(), kH, 2.0), 2.0 / 0.5625, 1e-14);
  EXPECT_NEAR(field_strength(Geometry::euclidean, origin(), {{0, 2, 0, 1}}, 8.0), 2.0, kTight);
}

TEST(Lerp, KnownPoints) {
  // A third of the way along a quarter circle: angle pi / 6.
  const Point4 m = geodesic_lerp(Geometry::spherical, origin(), {{1, 0, 0, 0}}, 1.0 / 3.0);
  EXPECT_LT(max_abs_diff(m.v, Vec4{0.5, 0, 0, std::sqrt(3.0) / 2}), kTight);
  const Point4 mh =
      geodesic_midpoint(Geometry::hyperbolic, exp_map(Geometry::hyperbolic, {-kLn2, 0, 0}), kH);
  EXPECT_LT(max_abs_diff(mh.v, origin().v), kTight);
  EXPECT_EQ(geodesic_lerp(Geometry::euclidean, {{0, 0, 0, 1}}, {{4, 8, 0, 1}}, 0.25).v,
            (Vec4{1, 2, 0, 1}));
  // Elliptic takes the short way: from g to the representative (r, 0, 0, -r) of (-r, 0, 0, r).
  const double r = std::sqrt(0.5);
  const Point4 me = geodesic_midpoint(Geometry::elliptic, origin(), {{r, 0, 0, -r}});
  EXPECT_LT(max_abs_diff(me.v, exp_map(Geometry::elliptic, {-kPi / 8, 0, 0}).v), kTight);
}

TEST(CenterOfMass, KnownWeights) {
  const Point4 pts[] = {{{0, 0, 0, 1}}, {{2, 0, 0, 1}}};
  const double w[] = {1, 3};
  EXPECT_EQ(center_of_mass(Geometry::euclidean, pts, w).v, (Vec4{1.5, 0, 0, 1}));
  EXPECT_EQ(center_of_mass(Geometry::euclidean, pts, {}).v, (Vec4{1, 0, 0, 1}));
  const Point4 sym[] = {kH, exp_map(Geometry::hyperbolic, {-kLn2, 0, 0})};
  EXPECT_LT(max_abs_diff(center_of_mass(Geometry::hyperbolic, sym, {}).v, origin().v), kTight);
  EXPECT_EQ(center_of_mass(Geometry::spherical, {}, {}).v, origin().v);
}

TEST(LookAt, KnownFrames) {
  for (Geometry g : test::kAllGeometries) {
    SCOPED_TRACE(geometry_name(g));
    // Looking down -z with y up from the origin is the identity camera.
    const Isometry c = look_at(g, origin(), exp_map(g, {0, 0, -1}), Tangent4{{0, 1, 0, 0}});
    EXPECT_LT(max_abs_diff(c.m, Mat4::identity()), kTight);
    // Looking along +x: back = -x, up = y, right = up x back = z.
    const Isometry cx = look_at(g, origin(), exp_map(g, {0.5, 0, 0}), Tangent4{{0, 2, 0, 0}});
    Mat4 expected;
    expected(2, 0) = 1;
    expected(1, 1) = 1;
    expected(0, 2) = -1;
    expected(3, 3) = 1;
    EXPECT_LT(max_abs_diff(cx.m, expected), kTight);
    // up parallel to the view direction falls back to another axis but stays a camera.
    const Isometry cu = look_at(g, origin(), exp_map(g, {0, 1, 0}), Tangent4{{0, 1, 0, 0}});
    EXPECT_LT(check_isometry(g, cu), 1e-15);
    EXPECT_LT(max_abs_diff((cu * Tangent4{{0, 0, -1, 0}}).v, Vec4{0, 1, 0, 0}), kTight);
  }
}

TEST(View, MovesEyeToOriginLookingDownMinusZ) {
  const Geometry h = Geometry::hyperbolic;
  const Isometry cam = look_at(h, kH, origin(), Tangent4{{0, 1, 0, 0}});
  const Mat4 V = view_matrix(h, cam);
  EXPECT_LT(max_abs_diff(V * kH.v, origin().v), kTight);
  // The target ends on the -z axis at distance ln 2.
  EXPECT_LT(max_abs_diff(V * origin().v, exp_map(h, {0, 0, -kLn2}).v), kTight);
}

TEST(Integrate, EuclideanStep) {
  const Particle p{{{0, 0, 0, 1}}, {{1, 0, 0, 0}}};
  const Particle q = integrate_step(Geometry::euclidean, p, Tangent4{{0, 1, 0, 0}}, 0.5);
  EXPECT_EQ(q.velocity.v, (Vec4{1, 0.5, 0, 0}));
  EXPECT_EQ(q.position.v, (Vec4{0.5, 0.25, 0, 1}));
}

TEST(Integrate, FreeMotionFollowsTheGeodesic) {
  // From g with unit speed along x, one step of 0.7 lands exactly at exp(0.7 x).
  for (Geometry g : {Geometry::spherical, Geometry::elliptic, Geometry::hyperbolic}) {
    SCOPED_TRACE(geometry_name(g));
    const Particle q = integrate_step(g, {origin(), {{1, 0, 0, 0}}}, Tangent4{}, 0.7);
    EXPECT_LT(max_abs_diff(q.position.v, exp_map(g, {0.7, 0, 0}).v), kTight);
    EXPECT_LT(max_abs_diff(q.velocity.v, transport_from_origin(g, q.position, {1, 0, 0}).v),
              kTight);
  }
}

TEST(Projection, KnownInputs) {
  EXPECT_LT(max_abs_diff(project_to_geometry(Geometry::hyperbolic, kH.v * 3.0).v, kH.v), kTight);
  EXPECT_LT(max_abs_diff(project_to_geometry(Geometry::hyperbolic, kH.v * -2.0).v, kH.v), kTight);
  EXPECT_LT(max_abs_diff(project_to_geometry(Geometry::spherical, kS.v * 0.5).v, kS.v), kTight);
  EXPECT_EQ(project_to_geometry(Geometry::euclidean, {2, 4, 6, 2}).v, (Vec4{1, 2, 3, 1}));
  EXPECT_EQ(project_to_tangent(Geometry::euclidean, origin(), {1, 2, 3, 4}).v, (Vec4{1, 2, 3, 0}));
  // Removing the g component at g: for every curved geometry the w part.
  EXPECT_EQ(project_to_tangent(Geometry::hyperbolic, origin(), {1, 2, 3, 4}).v, (Vec4{1, 2, 3, 0}));
  EXPECT_EQ(normalized(Geometry::hyperbolic, Tangent4{{0, 0, 5, 0}}).v, (Vec4{0, 0, 1, 0}));
  EXPECT_EQ(normalized(Geometry::hyperbolic, Tangent4{{0, 0, 0, 5}}).v, Vec4{});
}

}  // namespace
}  // namespace curvify
