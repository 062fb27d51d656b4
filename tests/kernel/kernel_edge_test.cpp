// Edge cases (d -> 0, the spherical antipode, elliptic d -> pi, hyperbolic d = 30) and one test
// per erratum of docs/math.md that a formula copied from the paper's listings would fail.
#include <limits>
#include <vector>

#include "test_util.h"

namespace curvify {
namespace {

using test::kPi;
using test::max_abs;
using test::max_abs_diff;
using test::relative_error;

constexpr Geometry kCurved[] = {Geometry::elliptic, Geometry::spherical, Geometry::hyperbolic};

// ---------------------------------------------------------------------------------------------
// d -> 0

TEST(SmallDistances, ExpLogAndDistanceKeepFullPrecision) {
  for (Geometry g : kCurved) {
    for (double d : {1e-12, 1e-8, 1e-5, 1e-3}) {
      SCOPED_TRACE(std::string(geometry_name(g)) + " d=" + std::to_string(d));
      const Vec3 X = Vec3{2, -3, 6} * (d / 7.0);  // |X| = d
      const Point4 p = exp_map(g, X);
      // sin d / d = 1 - d^2 / 6: the xyz part equals X to rounding (no cut-off at 1e-4).
      const double s = g == Geometry::hyperbolic ? std::sinh(d) / d : std::sin(d) / d;
      EXPECT_LT(max_abs_diff(p.v.xyz(), X * s), 1e-15 * d);
      EXPECT_NEAR(p.v.w, g == Geometry::hyperbolic ? std::cosh(d) : std::cos(d), 2e-16);
      EXPECT_LT(max_abs_diff(log_map(g, p), X), 1e-15 * d);
      // The chord form: acos(w) would return 0 or 1.5e-8 here.
      EXPECT_LT(relative_error(distance(g, origin(), p), d), 1e-15);
      // Two nearby points far from the origin.
      const Point4 q = exp_map(g, {0.5, 0.2, -0.1});
      const Isometry T = translation(g, q);
      const Point4 a = T * exp_map(g, X), b = T * exp_map(g, -X);
      // a and b are rounded to ~1e-16, so their distance can be only that accurate.
      EXPECT_NEAR(distance(g, a, b), 2 * d, 1e-15);
      // Attenuation sin^2 d and the direction, without cancellation.
      const double att =
          g == Geometry::hyperbolic ? std::sinh(d) * std::sinh(d) : std::sin(d) * std::sin(d);
      EXPECT_LT(relative_error(attenuation(g, origin(), p), att), 1e-15);
      // The direction is the xyz part; its w is zero to within the representation error of
      // the stored w (~d^2).
      const Tangent4 dir = direction(g, origin(), p);
      EXPECT_LT(max_abs_diff(dir.v.xyz(), p.v.xyz()), 1e-15 * d);
      EXPECT_LT(std::abs(dir.v.w), d * d + 1e-17);
      EXPECT_LT(relative_error(metric_norm(g, dir), std::sqrt(att)), 1e-15);
      // Transport and port of a normal at a tiny P: no 0/0.
      const Vec3 P[] = {X};
      const Vec3 N[] = {{0, 0, 1}};
      Vec4 pp[1], nn[1];
      port_points_and_normals(g, P, N, pp, nn);
      // Near the origin the differential is the identity to O(d^2), so the ported normal is
      // the transported one to that order: n = N - L K P (P . N) + O(d^2), w = -L S (P . N).
      EXPECT_LT(max_abs_diff(nn[0], transport_from_origin(g, p, N[0]).v), d * d + 1e-16);
      const double L = curvature_sign(g);
      const Vec3 xyz = Vec3{0, 0, 1} - X * (L * 0.5 * X.z);
      EXPECT_LT(max_abs_diff(nn[0].xyz(), xyz), d * d + 1e-16);
      EXPECT_NEAR(nn[0].w, -L * s * X.z, d * d * d + 1e-15 * d);
      // A geodesic between two points 2d apart.
      const Point4 m = geodesic_midpoint(g, a, b);
      EXPECT_LT(distance(g, m, T * origin()), 1e-15);
      EXPECT_NEAR(distance(g, geodesic_lerp(g, a, b, 0.25), a), 0.5 * d, 1e-15);
    }
  }
}

TEST(SmallDistances, ZeroIsExact) {
  for (Geometry g : test::kAllGeometries) {
    SCOPED_TRACE(geometry_name(g));
    EXPECT_EQ(exp_map(g, {}).v, origin().v);
    EXPECT_EQ(log_map(g, origin()), Vec3{});
    EXPECT_EQ(distance(g, origin(), origin()), 0.0);
    EXPECT_EQ(translation(g, origin()).m.m, Mat4::identity().m);
    const Vec3 P[] = {{0, 0, 0}, {0.1, 0, 0}};
    const Vec3 N[] = {{0, 2, 0}, {0, 0, 0}};
    Vec4 p[2], n[2];
    port_points_and_normals(g, P, N, p, n);
    EXPECT_EQ(p[0], origin().v);
    EXPECT_EQ(n[0], (Vec4{0, 1, 0, 0}));
    EXPECT_EQ(n[1], Vec4{});  // zero normal stays zero
    const Point4 pair[] = {origin(), origin()};
    EXPECT_EQ(geodesic_midpoint(g, origin(), origin()).v, origin().v);
    EXPECT_EQ(center_of_mass(g, pair, {}).v, origin().v);
  }
}

// ---------------------------------------------------------------------------------------------
// The spherical antipode qw = -1, and qw -> -1

// At d = pi the exponential map folds every direction onto the antipode (sigma = 0): the normal
// rule keeps the perpendicular part, the tangent rule the radial part, both unit and tangent; at
// d slightly beyond pi, sigma < 0 and the normal keeps its side of the surface.
TEST(Antipode, NormalAndTangentRulesAtSigmaZero) {
  for (Geometry g : {Geometry::spherical, Geometry::elliptic}) {
    SCOPED_TRACE(geometry_name(g));
    const Vec3 X{test::kPi, 0, 0};
    const Vec3 E = normalize(Vec3{1, 1, 0});
    const Point4 p = exp_map(g, X);
    const Tangent4 n = surface_normal(g, X, E), t = surface_tangent(g, X, E);
    for (const Tangent4& v : {n, t}) {
      EXPECT_NEAR(metric_dot(g, v.v, v.v), 1.0, 1e-12);
      EXPECT_NEAR(metric_dot(g, v.v, p.v), 0.0, 1e-12);
    }
    EXPECT_LT(max_abs_diff(n.v, transport_from_origin(g, p, {0, 1, 0}).v), 1e-12);
    EXPECT_LT(max_abs_diff(t.v, transport_from_origin(g, p, {1, 0, 0}).v), 1e-12);
    // Just beyond: the perpendicular part of the normal flips sign with sigma, as the normal of
    // the folded-over surface does.
    const Tangent4 beyond = surface_normal(g, {test::kPi + 0.1, 0, 0}, {0, 1, 0});
    EXPECT_LT(beyond.v.y, -0.99);
  }
}

TEST(Antipode, ExactAntipodeHasAWellDefinedTranslation) {
  for (Geometry g : {Geometry::spherical, Geometry::elliptic}) {
    SCOPED_TRACE(geometry_name(g));
    const Point4 q{{0, 0, 0, -1}};
    const Isometry T = translation(g, q);
    EXPECT_EQ(check_isometry(g, T), 0.0);
    EXPECT_EQ((T * origin()).v, q.v);
    // The rotation by pi in the xw-plane: orientation preserving.
    Mat4 expected = Mat4::identity();
    expected(0, 0) = expected(3, 3) = -1;
    EXPECT_EQ(T.m.m, expected.m);
    EXPECT_NEAR(test::det4(T.m), 1.0, 0);
    // It is the limit of translations approaching along x.
    const Isometry near = translation(g, exp_map(g, {kPi - 1e-9, 0, 0}));
    EXPECT_LT(max_abs_diff(near.m, T.m), 2e-9);
    EXPECT_EQ(transport_from_origin(g, q, {1, 2, 3}).v, (Vec4{-1, 2, 3, 0}));
    EXPECT_EQ(log_map(g, q), (Vec3{kPi, 0, 0}));
  }
}

TEST(Antipode, NearAntipodeTranslationStaysAccurate) {
  // q = exp(X) with |X| = pi - delta: qw = -cos(delta) = -1 + 1e-12. The reference is the
  // rotation by |X| in the plane of (X / |X|, w), built from cos and sin of delta.
  const double delta = std::sqrt(2e-12);
  const Vec3 u = normalize(Vec3{1, -2, 2});
  for (Geometry g : {Geometry::spherical, Geometry::elliptic}) {
    SCOPED_TRACE(geometry_name(g));
    const Point4 q = exp_map(g, u * (kPi - delta));
    ASSERT_NEAR(q.v.w, -1 + 1e-12, 1e-15);
    const Isometry T = translation(g, q);
    const double c = -std::cos(delta), s = std::sin(delta);  // cos and sin of pi - delta
    Mat4 R = Mat4::identity();
    const double uu[3] = {u.x, u.y, u.z};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) R(i, j) -= (1 - c) * uu[i] * uu[j];
      R(i, 3) = s * uu[i];
      R(3, i) = -s * uu[i];
    }
    R(3, 3) = c;
    EXPECT_LT(max_abs_diff(T.m, R), 2e-15);
    EXPECT_LT(check_isometry(g, T), 2e-15);
    EXPECT_LT(max_abs_diff((T * origin()).v, q.v), 1e-16);
    // The textbook I - qv qv^T / (1 + qw) with the rounded qw is off by ~1e-4: this test bites.
    double naive = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double qv[3] = {q.v.x, q.v.y, q.v.z};
        const double qi = qv[i], qj = qv[j];
        naive = std::max(naive, std::abs((i == j) - qi * qj / (1 + q.v.w) - R(i, j)));
      }
    EXPECT_GT(naive, 1e-12);
    // log, node placement and transport agree with the reference.
    EXPECT_LT(max_abs_diff(log_map(g, q), u * (kPi - delta)), 1e-15);
    EXPECT_LT(max_abs_diff(node_isometry(g, u * (kPi - delta) * 3.0, {}, 3.0).m, R), 2e-15);
    const Vec3 V{0.3, 0.1, -0.7};
    EXPECT_LT(max_abs_diff(transport_from_origin(g, q, V).v, R * Vec4{V.x, V.y, V.z, 0}), 2e-15);
  }
  // Directly given qw = -1 + 1e-12 with qv from |qv|^2 = (1 - qw)(1 + qw).
  const double qw = -1 + 1e-12;
  const Vec3 qv = u * std::sqrt((1 - qw) * (1 + qw));
  const Isometry T = translation(Geometry::spherical, {{qv.x, qv.y, qv.z, qw}});
  EXPECT_LT(check_isometry(Geometry::spherical, T), 2e-15);
  EXPECT_EQ((T * origin()).v, (Vec4{qv.x, qv.y, qv.z, qw}));
}

TEST(Antipode, EllipticDistanceFoldsNearPi) {
  const Geometry g = Geometry::elliptic;
  for (double delta : {1e-3, 1e-6, 1e-9}) {
    SCOPED_TRACE(delta);
    const double d = kPi - delta;
    const Point4 p = exp_map(g, {0, d, 0});
    // d -> pi in elliptic space is back at the origin: distance pi - d, accurately.
    EXPECT_NEAR(distance(g, origin(), p), kPi - d, 1e-15);
    EXPECT_NEAR(distance(Geometry::spherical, origin(), p), d, 1e-15);
    // Direction toward p from g points the short way (-y), length sin(pi - d).
    const Tangent4 dir = direction(g, origin(), p);
    EXPECT_LT(max_abs_diff(dir.v, Vec4{0, -std::sin(d), 0, 0}), 1e-15);
    EXPECT_NEAR(std::sqrt(attenuation(g, origin(), p)), std::sin(d), 1e-15);
    // Spherical direction at nearly antipodal points: accurate sin d, pointing +y.
    EXPECT_LT(
        max_abs_diff(direction(Geometry::spherical, origin(), p).v, Vec4{0, std::sin(d), 0, 0}),
        1e-15);
    // Midpoint in elliptic is the short-way midpoint.
    EXPECT_NEAR(distance(g, geodesic_midpoint(g, origin(), p), exp_map(g, {0, -0.5 * delta, 0})),
                0.0, 1e-15);
  }
  // Same point, other representative.
  auto rng = test::make_rng(7);
  const Point4 p = test::random_point(g, rng);
  EXPECT_EQ(distance(g, p, {-p.v}), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Far hyperbolic points

TEST(FarHyperbolic, DistanceThirtyStaysFiniteAndAccurate) {
  const Geometry g = Geometry::hyperbolic;
  const Vec3 u = normalize(Vec3{2, 3, -1});
  for (double d : {10.0, 20.0, 30.0}) {
    SCOPED_TRACE(d);
    const Vec3 X = u * d;
    const Point4 q = exp_map(g, X);
    for (double c : {q.v.x, q.v.y, q.v.z, q.v.w}) ASSERT_TRUE(std::isfinite(c));
    EXPECT_LT(relative_error(q.v.w, std::cosh(d)), 1e-15);
    EXPECT_LT(relative_error(length(q.v.xyz()), std::sinh(d)), 1e-15);
    EXPECT_LT(max_abs_diff(log_map(g, q), X), 4e-15 * d);
    // A chord-only distance would cancel (terms ~ e^(2d)); acosh(qw) does not.
    EXPECT_LT(relative_error(distance(g, origin(), q), d), 2e-16 * 4);
    EXPECT_LT(relative_error(distance(g, q, origin()), d), 2e-16 * 4);
    EXPECT_LT(relative_error(attenuation(g, origin(), q), std::sinh(d) * std::sinh(d)), 4e-15);
    // The translation is finite, takes g to q exactly and is an isometry relative to its size.
    const Isometry T = translation(g, q);
    for (double m : T.m.m) ASSERT_TRUE(std::isfinite(m));
    EXPECT_EQ((T * origin()).v, q.v);
    const double s = max_abs(T.m);
    EXPECT_LT(check_isometry(g, T) / (s * s), 4e-15);
    EXPECT_LT(max_abs_diff((inverse(g, T) * q).v, origin().v) / (s * s), 4e-15);
    // Ported normals: finite, tangent and unit relative to their size.
    const Vec3 P[] = {X};
    const Vec3 N[] = {normalize(Vec3{1, 0, 1})};
    Vec4 p[1], n[1];
    port_points_and_normals(g, P, N, p, n);
    for (double c : {n[0].x, n[0].y, n[0].z, n[0].w}) ASSERT_TRUE(std::isfinite(c));
    const double scale = max_abs(p[0]) * max_abs(n[0]);
    EXPECT_LT(std::abs(metric_dot(g, p[0], n[0])) / scale, 4e-15);
    EXPECT_LT(std::abs(metric_dot(g, n[0], n[0]) - 1) / (max_abs(n[0]) * max_abs(n[0])), 4e-15);
    // Projection leaves a far point where it is (the Eq. 36 scale would be noise there).
    const Point4 r = project_to_geometry(g, q.v);
    EXPECT_LT(relative_error(distance(g, origin(), r), d), 1e-15);
    EXPECT_LT(max_abs_diff(r.v, q.v) / max_abs(q.v), 1e-15);
  }
}

TEST(FarHyperbolic, CameraRelativeProductInDouble) {
  // docs/math.md Precision: compose view * model in double. Camera and object 10 radii out,
  // 0.5 apart: the product is a near-identity isometry correct to ~eps e^20 ~ 1e-7, where
  // float32 (eps 6e-8) would be off by ~30.
  const Geometry g = Geometry::hyperbolic;
  const Point4 eye = exp_map(g, {10, 0, 0});
  const Isometry cam = look_at(g, eye, origin(), Tangent4{{0, 1, 0, 0}});
  const Isometry model = translation(g, eye) * translation(g, exp_map(g, {0, 0.5, 0}));
  const Isometry relative{view_matrix(g, cam) * model.m};
  EXPECT_LT(check_isometry(g, relative), 1e-6);
  EXPECT_NEAR(distance(g, relative * origin(), origin()), 0.5, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// Errata of docs/math.md

TEST(Errata, E1_DirectionUsesTheCurvatureSign) {
  // Listing: to - from * dp. Hyperbolic needs to + from * dp, i.e. to - L dp from.
  auto rng = test::make_rng(1);
  const Geometry g = Geometry::hyperbolic;
  for (int i = 0; i < 1000; ++i) {
    const Point4 p = test::random_point(g, rng, 2), q = test::random_point(g, rng, 2);
    const Tangent4 dir = direction(g, p, q);
    const double d = distance(g, p, q);
    EXPECT_NEAR(metric_dot(g, p.v, dir.v), 0.0, 1e-12);
    EXPECT_NEAR(metric_norm(g, dir), std::sinh(d), 1e-12 * (1 + std::sinh(d)));
    const Vec4 wrong = q.v - metric_dot(g, p.v, q.v) * p.v;
    ASSERT_GT(std::abs(metric_dot(g, p.v, wrong)), 1.0);  // the listing's vector is not tangent
  }
}

TEST(Errata, E2_NormalizationUsesTheMetric) {
  // A unit radial tangent at a hyperbolic point 2 out: (cosh 2, 0, 0, sinh 2) has Euclidean
  // length sqrt(cosh 4) ~ 5.5 but metric length 1; GLSL normalize() would shrink it.
  const Geometry g = Geometry::hyperbolic;
  const Tangent4 v{{std::cosh(2.0), 0, 0, std::sinh(2.0)}};
  EXPECT_NEAR(metric_norm(g, v), 1.0, 1e-15);
  EXPECT_LT(max_abs_diff(normalized(g, v).v, v.v), 1e-14);
  EXPECT_LT(max_abs_diff(normalized(g, {v.v * 7.0}).v, v.v), 1e-14);
  // And attenuation is measured with the Lorentzian product: sinh^2 2, not |dir|_E^2.
  const Point4 p = exp_map(g, {2, 0, 0});
  const Point4 q = exp_map(g, {3, 0, 0});
  EXPECT_NEAR(attenuation(g, p, q), std::sinh(1.0) * std::sinh(1.0), 1e-13);
}

TEST(Errata, E3_NormalsAreCarriedToThePortedPoint) {
  // At P = (1, 0, 0) a normal along x tilts into w; R * T alone would leave (1, 0, 0, 0),
  // and the Unity code's transport by the unported point would use T((1, 0, 0, 1)).
  const Vec3 P[] = {{1, 0, 0}, {1, 0, 0}};
  const Vec3 N[] = {{1, 0, 0}, {0, 1, 0}};
  Vec4 p[2], n[2];
  port_points_and_normals(Geometry::hyperbolic, P, N, p, n);
  EXPECT_LT(max_abs_diff(n[0], Vec4{std::cosh(1.0), 0, 0, std::sinh(1.0)}), 1e-15);
  EXPECT_LT(max_abs_diff(n[1], Vec4{0, 1, 0, 0}), 1e-15);
  port_points_and_normals(Geometry::spherical, P, N, p, n);
  EXPECT_LT(max_abs_diff(n[0], Vec4{std::cos(1.0), 0, 0, -std::sin(1.0)}), 1e-15);
  EXPECT_NEAR(metric_dot(Geometry::spherical, p[0], n[0]), 0.0, 1e-16);
}

TEST(Errata, E4_AttenuationSquaresTheDotProduct) {
  auto rng = test::make_rng(4);
  for (Geometry g : kCurved) {
    for (int i = 0; i < 1000; ++i) {
      const Point4 p = test::random_point(g, rng, 1.5), q = test::random_point(g, rng, 1.5);
      const double pq = metric_dot(g, p.v, q.v);
      const double a = attenuation(g, p, q);
      ASSERT_NEAR(a, std::abs(1 - pq * pq), 1e-12 * (1 + pq * pq));
      // |1 - <p, q>|^2 as printed differs unless the points nearly coincide.
      if (distance(g, p, q) > 0.2 && std::abs(pq) > 0.1) {
        ASSERT_GT(std::abs(a - std::pow(std::abs(1 - pq), 2)), 1e-3);
      }
    }
  }
}

TEST(Errata, E5_ProjectionDividesTheFourVector) {
  // p* = p / sqrt(|<p, p>|) with the 4D p (the paper prints P).
  auto rng = test::make_rng(5);
  for (Geometry g : kCurved) {
    const double L = curvature_sign(g);
    for (int i = 0; i < 1000; ++i) {
      const Point4 p = test::random_point(g, rng);
      const double k = test::uniform(rng, 0.2, 5);
      const Point4 r = project_to_geometry(g, p.v * k);
      ASSERT_LT(max_abs_diff(r.v, p.v), 2e-15 * (1 + p.v.w * p.v.w) * max_abs(p.v));
      ASSERT_NEAR(metric_dot(g, r.v, r.v), L, 1e-13 * (1 + r.v.w * r.v.w));
    }
  }
  // Hyperbolic picks the upper sheet.
  EXPECT_GT(project_to_geometry(Geometry::hyperbolic, {0.75, 0, 0, -1.25}).v.w, 0);
}

TEST(Errata, E6_FieldsAttenuateWithDistance) {
  // The Unity code has no attenuation: strength would not change with distance.
  for (Geometry g : test::kAllGeometries) {
    SCOPED_TRACE(geometry_name(g));
    const Point4 near = exp_map(g, {0.5, 0, 0}), far = exp_map(g, {1.0, 0, 0});
    const double a = field_strength(g, origin(), near, 1.0);
    const double b = field_strength(g, origin(), far, 1.0);
    const double expected_ratio =
        g == Geometry::hyperbolic  ? std::pow(std::sinh(1.0) / std::sinh(0.5), 2)
        : g == Geometry::euclidean ? 4.0
                                   : std::pow(std::sin(1.0) / std::sin(0.5), 2);
    EXPECT_NEAR(a / b, expected_ratio, 1e-13);
  }
}

// ---------------------------------------------------------------------------------------------
// Batched porting contracts

TEST(Port, WritesOnlyAsManyAsGiven) {
  const Vec3 P[] = {{0.1, 0, 0}, {0, 0.2, 0}};
  std::vector<Vec4> out(3, Vec4{9, 9, 9, 9});
  port_points(Geometry::spherical, P, out);
  EXPECT_EQ(out[0], exp_map(Geometry::spherical, P[0]).v);
  EXPECT_EQ(out[1], exp_map(Geometry::spherical, P[1]).v);
  EXPECT_EQ(out[2], (Vec4{9, 9, 9, 9}));
  // Too small an output is never overrun.
  std::vector<Vec4> small(1);
  port_points(Geometry::hyperbolic, P, small);
  EXPECT_EQ(small[0], exp_map(Geometry::hyperbolic, P[0]).v);
}

}  // namespace
}  // namespace curvify
