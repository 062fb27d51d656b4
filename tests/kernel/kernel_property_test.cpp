// Randomized invariants (docs/math.md "Invariants to test"), thousands of fixed-seed samples per
// geometry. Sample points lie within sample_radius(g) of the origin (3 curved units for the
// curved geometries), so matrix entries stay below cosh 6 ~ 200 and double rounding below
// ~1e-12; every tolerance is orders of magnitude below what a wrong formula produces.
#include <limits>
#include <vector>

#include "test_util.h"

namespace curvify {
namespace {

using test::curved;
using test::kPi;
using test::kSamples;
using test::max_abs;
using test::max_abs_diff;

class KernelProperty : public testing::TestWithParam<Geometry> {
 protected:
  Geometry g = GetParam();
  double L = curvature_sign(GetParam());
  std::mt19937_64 rng = test::make_rng(static_cast<uint64_t>(GetParam()));
  // Error scale for products of isometries with entries up to `scale`.
  static double tol(double scale) { return 1e-15 * (1 + scale * scale) * 8; }
};

INSTANTIATE_TEST_SUITE_P(AllGeometries, KernelProperty, testing::ValuesIn(test::kAllGeometries),
                         test::geometry_param_name);

TEST_P(KernelProperty, ExpLandsOnTheGeometry) {
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 X = test::random_vec3(rng, 0, test::sample_radius(g));
    const Point4 p = exp_map(g, X);
    if (curved(g)) {
      ASSERT_NEAR(metric_dot(g, p.v, p.v), L, 1e-13 * (1 + p.v.w * p.v.w)) << i;
    } else {
      ASSERT_EQ(p.v.w, 1.0);
    }
    if (g == Geometry::hyperbolic) {
      ASSERT_GT(p.v.w, 0);
    }
    // exp at the origin of (X, 0) is exp_map.
    ASSERT_LT(max_abs_diff(exp_at(g, origin(), {{X.x, X.y, X.z, 0}}).v, p.v),
              1e-14 * (1 + max_abs(p.v)));
  }
}

TEST_P(KernelProperty, PortedNormalsAreUnitAndTangent) {
  std::vector<Vec3> P(kSamples), N(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    P[i] = test::random_vec3(rng, 0, test::sample_radius(g));
    N[i] = test::random_vec3(rng, 0.1, 3.0);  // deliberately not unit
  }
  std::vector<Vec4> p(kSamples), n(kSamples), p_only(kSamples);
  port_points_and_normals(g, P, N, p, n);
  port_points(g, P, p_only);
  for (int i = 0; i < kSamples; ++i) {
    const double scale = 1 + p[i].w * p[i].w;
    ASSERT_EQ(p[i], p_only[i]) << i;
    // exp_map is the scalar path (libm); the batch may run vectorized (SLEEF), within 6 ulp of
    // it (port_paths_test.cpp).
    ASSERT_LE(max_abs_diff(p[i], exp_map(g, P[i]).v),
              6 * std::numeric_limits<double>::epsilon() * max_abs(p[i]))
        << i;
    ASSERT_NEAR(test::tangent_residual(g, {p[i]}, n[i]), 0.0, 1e-14 * scale) << i;
    ASSERT_NEAR(metric_dot(g, n[i], n[i]), 1.0, 1e-14 * scale) << i;
    if (!curved(g)) {
      ASSERT_EQ(n[i].w, 0.0);
    }
    // The batched closed form is the translation matrix applied to the corrected direction.
    ASSERT_LT(max_abs_diff(n[i], surface_normal(g, P[i], N[i]).v), 1e-15 * scale) << i;
  }
}

// The normal and tangent rules against finite differences of the exponential map: for a surface
// through X with unit normal N, the images of two directions u, v in it are the chords
// exp(X + e u) - exp(X - e u); the ported normal must be metric-orthogonal to both (to within
// the O(e^2) of the central difference), and a ported tangent parallel to its chord. Plain
// parallel transport (Eq. 30) fails the same test by degrees.
TEST_P(KernelProperty, PortedNormalsAndTangentsMatchFiniteDifferences) {
  const double reach = g == Geometry::hyperbolic ? 6.0 : g == Geometry::euclidean ? 5.0 : 3.0;
  double worst_normal = 0, worst_tangent = 0, worst_transport = 0;
  for (int i = 0; i < kSamples / 4; ++i) {
    const Vec3 X = test::random_vec3(rng, 0, reach), N = test::random_unit(rng);
    Vec3 u = normalize(cross(N, test::random_unit(rng)));
    const Vec3 v = cross(N, u);
    const double e = 1e-5 * std::max(1.0, length(X));
    auto chord = [&](const Vec3& dir) {
      const Vec4 d = exp_map(g, X + dir * e).v - exp_map(g, X - dir * e).v;
      return d / std::sqrt(std::max(1e-300, metric_dot(g, d, d)));
    };
    const Vec4 cu = chord(u), cv = chord(v);
    const Tangent4 n = surface_normal(g, X, N);
    // The angle between n and the true normal: asin of its component in the surface.
    const double in_plane = std::hypot(metric_dot(g, n.v, cu), metric_dot(g, n.v, cv));
    worst_normal = std::max(worst_normal, std::asin(std::min(1.0, in_plane)));
    const Tangent4 transported = transport_from_origin(g, exp_map(g, X), N);
    worst_transport = std::max(
        worst_transport, std::asin(std::min(1.0, std::hypot(metric_dot(g, transported.v, cu),
                                                            metric_dot(g, transported.v, cv)))));
    const Tangent4 t = surface_tangent(g, X, u);
    const double along = metric_dot(g, t.v, cu);
    worst_tangent = std::max(worst_tangent, std::acos(std::min(1.0, along)));
    const double w = exp_map(g, X).v.w, scale = 1 + w * w;  // coordinates grow like cosh d
    ASSERT_NEAR(metric_dot(g, t.v, t.v), 1.0, 1e-14 * scale);
    ASSERT_NEAR(metric_dot(g, t.v, n.v), 0.0, 1e-14 * scale) << "the tangent lies in the surface";
  }
  const double degree = std::numbers::pi / 180;
  EXPECT_LT(worst_normal, 1e-3 * degree);
  EXPECT_LT(worst_tangent, 1e-3 * degree);
  if (curved(g)) {
    EXPECT_GT(worst_transport, 5 * degree) << "the test must tell transport from the rule";
  }
}

TEST_P(KernelProperty, TranslationsAreIsometriesTakingOriginToTarget) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 q = test::random_point(g, rng);
    const Isometry T = translation(g, q);
    const double s = max_abs(T.m);
    ASSERT_LT(check_isometry(g, T), tol(s)) << i;
    ASSERT_LT(max_abs_diff((T * origin()).v, q.v), 1e-15 * s) << i;
    // Parallel transport along the geodesic: the direction of q at g becomes the geodesic's
    // direction at q (pointing away from g).
    const Tangent4 along = transport_from_origin(g, q, log_map(g, q));
    // (On S^3: elliptic direction() would aim at the nearer representative of g.)
    const Geometry s3 = g == Geometry::elliptic ? Geometry::spherical : g;
    const Tangent4 away{-direction(s3, q, origin()).v};
    if (curved(g) && distance(s3, origin(), q) > 1e-3 && distance(s3, origin(), q) < 1.5) {
      ASSERT_LT(max_abs_diff(normalized(g, along).v, normalized(g, away).v), 1e-12 * s * s) << i;
    }
  }
}

TEST_P(KernelProperty, RotationsCompositionsAndNodesAreIsometries) {
  for (int i = 0; i < kSamples; ++i) {
    const Isometry R = rotation(test::random_quat(rng));
    ASSERT_LT(check_isometry(g, R), 4e-15) << i;
    ASSERT_EQ((R * origin()).v, origin().v);
    const Isometry A = test::random_isometry(g, rng, 1.5), B = test::random_isometry(g, rng, 1.5);
    const Isometry C = A * B;
    ASSERT_LT(check_isometry(g, C), tol(max_abs(C.m))) << i;
    const double radius = test::uniform(rng, 0.5, 4.0);
    const Vec3 t = test::random_vec3(rng, 0, test::sample_radius(g) * radius);
    const Quat r = test::random_quat(rng);
    const Isometry node = node_isometry(g, t, r, radius);
    ASSERT_LT(check_isometry(g, node), tol(max_abs(node.m))) << i;
    const Isometry ref = translation(g, exp_map(g, t / radius)) * rotation(r);
    ASSERT_LT(max_abs_diff(node.m, ref.m), 1e-14 * (1 + max_abs(ref.m))) << i;
  }
}

TEST_P(KernelProperty, InverseTranslationIsTranslationToMinusLog) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 q = test::random_point(g, rng);
    const Isometry T = translation(g, q);
    const Isometry Ti = inverse(g, T);
    const double s = max_abs(T.m);
    const Isometry back = translation(g, exp_map(g, -log_map(g, q)));
    ASSERT_LT(max_abs_diff(Ti.m, back.m), 1e-14 * s) << i;
    ASSERT_LT(max_abs_diff((T * Ti).m, Mat4::identity()), tol(s)) << i;
    ASSERT_LT(max_abs_diff((Ti * T).m, Mat4::identity()), tol(s)) << i;
    // Any isometry: M * M^-1 = I.
    const Isometry M = test::random_isometry(g, rng, 2.0);
    ASSERT_LT(max_abs_diff((M * inverse(g, M)).m, Mat4::identity()), tol(max_abs(M.m))) << i;
  }
}

TEST_P(KernelProperty, DistanceFromOriginIsLengthOfX) {
  const double range = g == Geometry::hyperbolic ? 30.0 : curved(g) ? kPi : 100.0;
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 X = test::random_vec3(rng, 0, range);
    const double d = length(X);
    // Elliptic distances fold at pi / 2 (p and -p are one point).
    const double expected = g == Geometry::elliptic ? std::min(d, kPi - d) : d;
    const Point4 p = exp_map(g, X);
    ASSERT_NEAR(distance(g, origin(), p), expected, 4e-15 * (1 + expected)) << i << " d=" << d;
    ASSERT_NEAR(distance(g, p, origin()), expected, 4e-15 * (1 + expected)) << i;
  }
}

TEST_P(KernelProperty, LogInvertsExp) {
  // Spherical and elliptic: |X| < pi; hyperbolic: up to 30; Euclidean: anything.
  const double range = g == Geometry::hyperbolic ? 30.0 : curved(g) ? kPi - 1e-6 : 100.0;
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 X = test::random_vec3(rng, 0, range);
    const Vec3 Y = log_map(g, exp_map(g, X));
    ASSERT_LT(max_abs_diff(X, Y), 4e-15 * (1 + length(X))) << i;
  }
}

TEST_P(KernelProperty, ViewTimesCameraIsIdentity) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 eye = test::random_point(g, rng, 2.0);
    Point4 target = test::random_point(g, rng, 2.0);
    if (distance(g, eye, target) < 1e-3) continue;
    // Elliptic cameras look at the nearer representative.
    if (g == Geometry::elliptic && dot4(eye.v, target.v) < 0) target = {-target.v};
    const Tangent4 up{test::random_vec4(rng)};
    const Isometry C = look_at(g, eye, target, up);
    const double s = max_abs(C.m);
    ASSERT_LT(check_isometry(g, C), tol(s)) << i;
    ASSERT_LT(max_abs_diff((view_matrix(g, C) * C.m), Mat4::identity()), tol(s)) << i;
    // The eye column is the eye, the camera looks at the target: V target is on the -z axis.
    ASSERT_LT(max_abs_diff((C * origin()).v, eye.v), 1e-15 * s) << i;
    const Vec4 t = view_matrix(g, C) * target.v;
    ASSERT_LT(std::hypot(t.x, t.y), 1e-13 * s * s) << i;
    ASSERT_LT(t.z, 0.0) << i;
    // Right-handed (right = up x back at the origin): det C = +1.
    ASSERT_NEAR(test::det4(C.m), 1.0, 1e-12 * s * s * s * s) << i;
  }
}

TEST_P(KernelProperty, IsometriesPreserveDistanceAndMetric) {
  for (int i = 0; i < kSamples; ++i) {
    const Isometry M = test::random_isometry(g, rng, 2.0);
    const Point4 p = test::random_point(g, rng, 1.5), q = test::random_point(g, rng, 1.5);
    const Point4 Mp = M * p, Mq = M * q;
    const double s = max_abs(M.m);
    ASSERT_NEAR(distance(g, Mp, Mq), distance(g, p, q), 1e-13 * s * s) << i;
    const Tangent4 u = test::random_tangent(g, rng, p), v = test::random_tangent(g, rng, p);
    ASSERT_NEAR(metric_dot(g, (M * u).v, (M * v).v), metric_dot(g, u.v, v.v),
                1e-13 * s * s * (1 + max_abs(u.v) * max_abs(v.v)))
        << i;
    if (curved(g)) {
      ASSERT_NEAR(metric_dot(g, Mp.v, Mq.v), metric_dot(g, p.v, q.v), 1e-13 * s * s * 100) << i;
    }
    // Transport from the origin preserves the metric too.
    const Vec3 A = test::random_vec3(rng, 0, 2), B = test::random_vec3(rng, 0, 2);
    const Tangent4 ta = transport_from_origin(g, q, A), tb = transport_from_origin(g, q, B);
    ASSERT_NEAR(metric_dot(g, ta.v, tb.v), dot(A, B), 1e-13 * (1 + q.v.w * q.v.w)) << i;
    ASSERT_NEAR(test::tangent_residual(g, q, ta.v), 0.0, 1e-13 * (1 + q.v.w * q.v.w)) << i;
  }
}

TEST_P(KernelProperty, LerpEndpointsAndMidpoint) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 p = test::random_point(g, rng, 1.5), q = test::random_point(g, rng, 1.5);
    const double d = distance(g, p, q);
    const double tol = 1e-14 * (1 + p.v.w * p.v.w + q.v.w * q.v.w);
    ASSERT_NEAR(distance(g, geodesic_lerp(g, p, q, 0.0), p), 0.0, tol) << i;
    ASSERT_NEAR(distance(g, geodesic_lerp(g, p, q, 1.0), q), 0.0, tol) << i;
    const Point4 m = geodesic_midpoint(g, p, q);
    ASSERT_NEAR(distance(g, m, p), 0.5 * d, tol) << i;
    ASSERT_NEAR(distance(g, m, q), 0.5 * d, tol) << i;
    const double t = test::uniform(rng, 0, 1);
    const Point4 r = geodesic_lerp(g, p, q, t);
    if (curved(g)) {
      ASSERT_NEAR(metric_dot(g, r.v, r.v), L, tol * 4) << i;
    }
    ASSERT_NEAR(distance(g, p, r), t * d, tol) << i;
    ASSERT_NEAR(distance(g, r, q), (1 - t) * d, tol) << i;
  }
}

TEST_P(KernelProperty, PlanesAreOrthogonalToTheirPoints) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 p = test::random_point(g, rng, 2), a = test::random_point(g, rng, 2),
                 b = test::random_point(g, rng, 2);
    const Vec4 n = plane_through(g, p, a, b);
    const double tol = 1e-13 * (1 + p.v.w * p.v.w + a.v.w * a.v.w + b.v.w * b.v.w);
    if (curved(g)) {
      ASSERT_NEAR(metric_dot(g, n, p.v), 0.0, tol) << i;
      ASSERT_NEAR(metric_dot(g, n, a.v), 0.0, tol) << i;
      ASSERT_NEAR(metric_dot(g, n, b.v), 0.0, tol) << i;
      ASSERT_NEAR(metric_dot(g, n, n), 1.0, 1e-14) << i;
    } else {
      ASSERT_NEAR(dot4(n, p.v), 0.0, tol * 100) << i;
      ASSERT_NEAR(dot4(n, a.v), 0.0, tol * 100) << i;
      ASSERT_NEAR(dot4(n, b.v), 0.0, tol * 100) << i;
      ASSERT_NEAR(length(n.xyz()), 1.0, 1e-14) << i;
    }
    ASSERT_NEAR(point_plane_distance(g, a, n), 0.0, tol * 100) << i;
  }
}

TEST_P(KernelProperty, PointPlaneDistanceAlongTheNormal) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 p = test::random_point(g, rng, 1.5), a = test::random_point(g, rng, 1.5),
                 b = test::random_point(g, rng, 1.5);
    const Vec4 n = plane_through(g, p, a, b);
    if (n == Vec4{}) continue;
    // The unit normal at p as a tangent vector: n itself in curved space, (N, 0) in Euclidean.
    const Tangent4 normal_at_p = curved(g) ? Tangent4{n} : Tangent4{{n.x, n.y, n.z, 0}};
    const double s = test::uniform(rng, -1.2, 1.2);
    const Point4 x = exp_at(g, p, {normal_at_p.v * s});
    const double tol = 1e-13 * (1 + p.v.w * p.v.w) * (1 + max_abs(n));
    ASSERT_NEAR(point_plane_distance(g, x, n), s, tol) << i;
    ASSERT_NEAR(point_plane_distance(g, x, -1.0 * n), -s, tol) << i;
    ASSERT_NEAR(point_plane_distance(g, x, 2.5 * n), s, tol) << i;  // n need not be unit
  }
}

TEST_P(KernelProperty, PointSegmentDistance) {
  // Elliptic segments must stay short of pi / 2 for the geometry to be the one of S^3 locally.
  const double radius = g == Geometry::elliptic ? 0.6 : 1.2;
  int interior = 0, endpoint = 0;
  for (int i = 0; i < kSamples; ++i) {
    const Point4 a = test::random_point(g, rng, radius), b = test::random_point(g, rng, radius);
    if (distance(g, a, b) < 1e-2) continue;
    const double s = test::uniform(rng, 0.01, 0.5);
    const double tol = 1e-13 * (1 + a.v.w * a.v.w + b.v.w * b.v.w);
    // Off the interior: perpendicular to the segment at an interior point m.
    const double t = test::uniform(rng, 0.1, 0.9);
    const Point4 m = geodesic_lerp(g, a, b, t);
    const Tangent4 along = normalized(g, direction(g, m, b));
    Tangent4 w = test::random_unit_tangent(g, rng, m);
    w = normalized(g, {w.v - metric_dot(g, w.v, along.v) * along.v});
    if (w.v == Vec4{}) continue;
    const Point4 x = exp_at(g, m, {w.v * s});
    ASSERT_NEAR(point_segment_distance(g, x, a, b), s, tol) << i;
    ++interior;
    // Off an endpoint: any direction making an obtuse angle with the segment at a.
    const Tangent4 toward_b = normalized(g, direction(g, a, b));
    Tangent4 e = test::random_unit_tangent(g, rng, a);
    if (metric_dot(g, e.v, toward_b.v) > 0) e = {-e.v};
    const Point4 y = exp_at(g, a, {e.v * s});
    ASSERT_NEAR(point_segment_distance(g, y, a, b), s, tol) << i;
    ASSERT_NEAR(point_segment_distance(g, y, b, a), s, tol) << i;
    ++endpoint;
    // Points of the segment are at distance 0.
    ASSERT_NEAR(point_segment_distance(g, m, a, b), 0.0, tol * 10) << i;
  }
  EXPECT_GT(interior, kSamples / 2);
  EXPECT_GT(endpoint, kSamples / 2);
}

TEST_P(KernelProperty, AttenuationIsSquaredSineOfDistance) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 p = test::random_point(g, rng, 1.5), q = test::random_point(g, rng, 1.5);
    const double d = distance(g, p, q);
    const double expected = g == Geometry::hyperbolic ? std::sinh(d) * std::sinh(d)
                            : curved(g)               ? std::sin(d) * std::sin(d)
                                                      : d * d;
    const double a = attenuation(g, p, q);
    ASSERT_NEAR(a, expected, 1e-13 * (1 + expected) * (1 + p.v.w * p.v.w)) << i;
    // Eq. 32 corrected: |1 - <p, q>^2| (curved).
    if (curved(g)) {
      const double pq = metric_dot(g, p.v, q.v);
      ASSERT_NEAR(a, std::abs(1 - pq * pq), 1e-12 * (1 + pq * pq)) << i;
    }
    // direction is tangent at p, field_direction unit, field_strength charge / a.
    const Tangent4 dir = direction(g, p, q);
    ASSERT_NEAR(test::tangent_residual(g, p, dir.v), 0.0, 1e-13 * (1 + p.v.w * p.v.w)) << i;
    const Tangent4 f = field_direction(g, p, q);
    ASSERT_NEAR(metric_dot(g, f.v, f.v), 1.0, 1e-13) << i;
    ASSERT_NEAR(field_strength(g, p, q, 3.0), 3.0 / a, 1e-12 * (3.0 / a)) << i;
    // Moving a tiny step along the field direction gets closer to the source.
    if (d > 1e-3 && d < 1.4) {
      ASSERT_LT(distance(g, exp_at(g, p, {f.v * 1e-4}), q), d) << i;
    }
  }
}

TEST_P(KernelProperty, CenterOfSymmetricPairIsOrigin) {
  // The short way between exp(X) and exp(-X) passes through g below pi / 2 on S^3, below
  // pi / 4 in elliptic space (beyond, the other way round is shorter).
  const double range = g == Geometry::spherical  ? kPi / 2 - 1e-3
                       : g == Geometry::elliptic ? kPi / 4 - 1e-3
                                                 : 3.0;
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 X = test::random_vec3(rng, 0, range);
    const Point4 pair[] = {exp_map(g, X), exp_map(g, -X)};
    const double w[] = {2.5, 2.5};
    const Point4 c = center_of_mass(g, pair, w);
    ASSERT_NEAR(distance(g, c, origin()), 0.0, 1e-14) << i;
    if (g == Geometry::elliptic) {
      // -exp(-X) is the same elliptic point: the representative must not matter.
      const Point4 other[] = {pair[0], {-pair[1].v}};
      ASSERT_NEAR(distance(g, center_of_mass(g, other, w), origin()), 0.0, 1e-14) << i;
    }
    // The center moves with the points (isometry equivariance).
    const Isometry M = test::random_isometry(g, rng, 1.5);
    const Point4 moved[] = {M * pair[0], M * pair[1]};
    ASSERT_NEAR(distance(g, center_of_mass(g, moved, {}), M * origin()), 0.0,
                1e-12 * max_abs(M.m) * max_abs(M.m))
        << i;
  }
}

TEST_P(KernelProperty, IntegrationStaysOnTheManifold) {
  const int steps = 200;
  for (int i = 0; i < kSamples / 20; ++i) {
    Particle particle{test::random_point(g, rng, 1.0), {}};
    particle.velocity = {test::random_tangent(g, rng, particle.position).v * 0.5};
    const Point4 source = test::random_point(g, rng, 1.0);
    for (int k = 0; k < steps; ++k) {
      // A weak attracting field plus an off-tangent perturbation that must be projected away.
      const double a = std::min(field_strength(g, particle.position, source, 0.01), 1.0);
      const Tangent4 acc{field_direction(g, particle.position, source).v * a +
                         test::random_vec4(rng) * 0.01};
      particle = integrate_step(g, particle, acc, 0.01);
      const Vec4& p = particle.position.v;
      const double scale = 1 + p.w * p.w;
      if (curved(g)) {
        ASSERT_NEAR(metric_dot(g, p, p), L, 1e-14 * scale) << i << " step " << k;
      } else {
        ASSERT_EQ(p.w, 1.0);
      }
      if (g == Geometry::hyperbolic) {
        ASSERT_GT(p.w, 0);
      }
      ASSERT_NEAR(test::tangent_residual(g, particle.position, particle.velocity.v), 0.0,
                  1e-14 * scale * (1 + max_abs(particle.velocity.v)))
          << i << " step " << k;
    }
  }
}

TEST_P(KernelProperty, FreeMotionConservesSpeedAndFollowsTheGeodesic) {
  for (int i = 0; i < kSamples / 20; ++i) {
    const Point4 start = test::random_point(g, rng, 1.0);
    const Tangent4 v{test::random_unit_tangent(g, rng, start).v * 0.4};
    Particle particle{start, v};
    for (int k = 0; k < 50; ++k) particle = integrate_step(g, particle, Tangent4{}, 0.1);
    // 50 steps of 0.1 at speed 0.4: distance 2 along the geodesic from start.
    ASSERT_LT(max_abs_diff(particle.position.v, exp_at(g, start, {v.v * 5.0}).v), 1e-12) << i;
    ASSERT_NEAR(metric_norm(g, particle.velocity), 0.4, 1e-13) << i;
  }
}

TEST_P(KernelProperty, ProjectionsFixTheirTargets) {
  for (int i = 0; i < kSamples; ++i) {
    const Point4 p = test::random_point(g, rng);
    // Idempotent on points of the geometry; undoes scaling.
    ASSERT_LT(max_abs_diff(project_to_geometry(g, p.v).v, p.v), 1e-15 * (1 + max_abs(p.v))) << i;
    // Undoing a scale: -<p, p> ~ 1 is a difference of terms ~ w^2, so the recovered scale is
    // known to eps w^2 only.
    const double k = test::uniform(rng, 0.1, 10);
    ASSERT_LT(max_abs_diff(project_to_geometry(g, p.v * k).v, p.v),
              2e-15 * (1 + p.v.w * p.v.w) * (1 + max_abs(p.v)))
        << i;
    // A perturbed point lands on the geometry.
    const Point4 r = project_to_geometry(g, p.v + test::random_vec4(rng) * 1e-3);
    if (curved(g)) {
      ASSERT_NEAR(metric_dot(g, r.v, r.v), L, 1e-13 * (1 + r.v.w * r.v.w)) << i;
    }
    // Tangent projection: orthogonal to p, idempotent, normalized is unit.
    const Tangent4 t = project_to_tangent(g, p, test::random_vec4(rng));
    ASSERT_NEAR(test::tangent_residual(g, p, t.v), 0.0, 1e-13 * (1 + p.v.w * p.v.w)) << i;
    // One pass leaves <p, t> ~ eps |p|^2 |v|, so a second moves t by ~eps |p|^3 |v|.
    ASSERT_LT(max_abs_diff(project_to_tangent(g, p, t.v).v, t.v),
              4e-15 * std::pow(1 + p.v.w * p.v.w, 1.5) * (1 + max_abs(t.v)))
        << i;
    // <t, t> cancels in the Lorentzian metric: error ~ eps |t|_E^2.
    const Tangent4 nt = normalized(g, t);
    ASSERT_NEAR(metric_norm(g, nt), 1.0, 2e-15 * (1 + max_abs(nt.v) * max_abs(nt.v))) << i;
  }
}

}  // namespace
}  // namespace curvify
