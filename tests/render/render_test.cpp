// Rendered images measured against geometry (docs/math.md, "Invariants to test"): angular radii
// of geodesic spheres, the depth AOV against analytic geodesic distances, isometry invariance
// far from the origin, the elliptic antipodal image and the spherical long way round, and the
// falloff of a point light.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "test_scenes.h"

namespace curvify::testing {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFov = kPi / 3;  // 60 degrees
constexpr int kSize = 255;        // odd: the middle row goes through the image centre

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  }
};

RenderSettings settings(Shading shading, int samples = 4, bool depth = false) {
  RenderSettings s;
  s.width = s.height = kSize;
  s.samples = samples;
  s.background = {0, 0, 0, 1};
  s.shading = shading;
  s.ambient = 0;
  s.depth_aov = depth;
  return s;
}

const char* name(Geometry g) {
  return geometry_name(g).data();
}

// The camera at the origin looking along -z, near and far to suit the geometry.
View origin_camera(Geometry g) {
  const bool compact = g == Geometry::elliptic || g == Geometry::spherical;
  return camera(Isometry{}, kFov, 0.05, compact ? kPi - 0.05 : 20);
}

Image render(const Scene& s, const View& view, const RenderSettings& rs) {
  Renderer renderer(s);
  return renderer.render(pose_scene(s), view, rs);
}

// ---------------------------------------------------------------------------------------------
// A geodesic sphere of radius r at distance d has angular radius asin(sinh r / sinh d) (H),
// asin(sin r / sin d) (E, S), asin(r / d) (Euclidean).

struct SphereCase {
  Geometry g;
  double r, d;
};

void PrintTo(const SphereCase& c, std::ostream* os) {
  *os << geometry_name(c.g) << " r=" << c.r << " d=" << c.d;
}

class AngularRadius : public RenderTest, public ::testing::WithParamInterface<SphereCase> {};

TEST_P(AngularRadius, MatchesTheGeometryWithinAPixel) {
  const auto [g, r, d] = GetParam();
  Scene s = curved_scene(g, 2.0);
  add_node(s, add_sphere(s, r, add_material(s, 1, 1, 1)), move(g, {0, 0, -d}));
  const Image image = render(s, origin_camera(g), settings(Shading::unlit));

  const double expected = pixels_of_angle(angular_radius(g, r, d), kFov, kSize);
  const double from_area = std::sqrt(covered_area(image) / kPi);
  const double from_row = row_coverage(image, kSize / 2) / 2;
  EXPECT_NEAR(from_area, expected, 1.0) << name(g) << " r=" << r << " d=" << d;
  EXPECT_NEAR(from_row, expected, 1.0) << name(g) << " r=" << r << " d=" << d;
  // The geometries differ by far more than the tolerance here, so a wrong geometry fails.
  if (g != Geometry::euclidean) {
    const double flat = pixels_of_angle(angular_radius(Geometry::euclidean, r, d), kFov, kSize);
    EXPECT_GT(std::abs(flat - expected), 3.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Spheres, AngularRadius,
    ::testing::Values(
        SphereCase{Geometry::euclidean, 0.3, 1.2}, SphereCase{Geometry::euclidean, 0.5, 2.0},
        SphereCase{Geometry::hyperbolic, 0.3, 1.2}, SphereCase{Geometry::hyperbolic, 0.5, 2.0},
        SphereCase{Geometry::hyperbolic, 1.0, 2.5}, SphereCase{Geometry::elliptic, 0.3, 1.2},
        SphereCase{Geometry::elliptic, 0.4, 2.0},  // past the equator, still in front
        SphereCase{Geometry::spherical, 0.3, 1.2}, SphereCase{Geometry::spherical, 0.4, 2.0}),
    [](const auto& info) {
      return std::string(geometry_name(info.param.g)) + "_" + std::to_string(info.index);
    });

// ---------------------------------------------------------------------------------------------
// The depth AOV is the geodesic distance from the eye, in source units.

class DepthAov : public RenderTest, public ::testing::WithParamInterface<Geometry> {};

TEST_P(DepthAov, SphereFrontIsAtDMinusR) {
  const Geometry g = GetParam();
  const double R = 2.0, r = 0.3, d = 1.2;
  Scene s = curved_scene(g, R);
  add_node(s, add_sphere(s, r, add_material(s, 1, 1, 1)), move(g, {0, 0, -d}));
  const Image image = render(s, origin_camera(g), settings(Shading::unlit, 1, true));
  ASSERT_EQ(image.depth.size(), std::size_t(kSize) * kSize);
  // The centre ray meets the sphere at distance d - r, up to the tessellation's chord.
  EXPECT_NEAR(image.depth_at(kSize / 2, kSize / 2), (d - r) * R, 2e-3 * R) << name(g);
  EXPECT_TRUE(std::isinf(image.depth_at(0, 0))) << "background is +inf";
  EXPECT_GT(image.depth_at(0, 0), 0.0f);
}

TEST_P(DepthAov, PlaneMatchesTheRightTriangleAtEveryPixel) {
  // A plane at distance D facing the eye: the ray at angle theta from its normal meets it after
  // c with cos theta = tanh D / tanh c (H), tan D / tan c (E, S), D / c (Euclidean).
  const Geometry g = GetParam();
  const double R = 3.0, D = 0.5;
  Scene s = curved_scene(g, R);
  add_node(s, add_plane(s, 1.4, add_material(s, 1, 1, 1)), move(g, {0, 0, -D}));
  const Image image = render(s, origin_camera(g), settings(Shading::unlit, 1, true));
  const double t = std::tan(kFov / 2);
  int checked = 0;
  double worst = 0;
  for (int y = 0; y < kSize; y += 7)
    for (int x = 0; x < kSize; x += 7) {
      const double nx = ((x + 0.5) / kSize * 2 - 1) * t, ny = (1 - (y + 0.5) / kSize * 2) * t;
      const double cos_theta = 1 / std::sqrt(1 + nx * nx + ny * ny);
      double c = D / cos_theta;
      if (g == Geometry::hyperbolic) c = std::atanh(std::tanh(D) / cos_theta);
      if (g == Geometry::elliptic || g == Geometry::spherical)
        c = std::atan(std::tan(D) / cos_theta);
      // The plane piece ends at exp((+-1.4, +-1.4, 0)); check only well inside it.
      const double offset =
          std::hypot(nx, ny) / std::sqrt(nx * nx + ny * ny + 1) * c;  // ~ along the plane
      if (std::abs(offset) > 1.0) continue;
      const float depth = image.depth_at(x, y);
      ASSERT_TRUE(std::isfinite(depth)) << name(g) << " pixel " << x << "," << y;
      worst = std::max(worst, std::abs(depth - c * R) / (c * R));
      ++checked;
    }
  EXPECT_GT(checked, 300);
  EXPECT_LT(worst, 2e-5) << name(g);
}

INSTANTIATE_TEST_SUITE_P(Geometries, DepthAov,
                         ::testing::Values(Geometry::euclidean, Geometry::hyperbolic,
                                           Geometry::elliptic, Geometry::spherical),
                         [](const auto& info) { return std::string(geometry_name(info.param)); });

// ---------------------------------------------------------------------------------------------
// Moving camera and scene by the same isometry, 12 curvature radii away, changes nothing: the
// double-precision camera-relative path (a float32 view * model would be off by ~e^24 ulps).

class FarAway : public RenderTest, public ::testing::WithParamInterface<Geometry> {};

TEST_P(FarAway, SameImageTwelveRadiiFromTheOrigin) {
  const Geometry g = GetParam();
  auto scene_at = [&](const Isometry& M) {
    Scene s = curved_scene(g, 1.0);
    const int white = add_material(s, 1, 1, 1), red = add_material(s, 1, 0.2, 0.1);
    add_node(s, add_sphere(s, 0.3, white, 96, 48), M * move(g, {0, 0, -1.2}));
    add_node(s, add_sphere(s, 0.15, red, 64, 32), M * move(g, {0.35, 0.2, -0.8}));
    add_node(s, add_plane(s, 0.8, red, 8),
             M * move(g, {0, -0.4, -1.0}) * rotation({-0.7071068, 0, 0, 0.7071068}));
    return s;
  };
  const Isometry far = move(g, Vec3{0.6, 0.8, 0} * 12.0) * rotation({0.2, 0.5, -0.1, 0.84});
  const View near_view = origin_camera(g);
  View far_view = near_view;
  far_view.world_from_camera = far * near_view.world_from_camera;

  const RenderSettings rs = settings(Shading::normals, 1, true);
  const Image a = render(scene_at(Isometry{}), near_view, rs);
  const Image b = render(scene_at(far), far_view, rs);
  int differing = 0, lit = 0;
  std::vector<double> depth_errors;  // relative
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    if (std::isfinite(a.depth[i])) ++lit;
    double diff = 0;
    for (int c = 0; c < 3; ++c)
      diff = std::max(diff, double(std::abs(a.rgba[i * 4 + c] - b.rgba[i * 4 + c])));
    if (diff > 0.02) ++differing;
    if (std::isfinite(a.depth[i]) && std::isfinite(b.depth[i]))
      depth_errors.push_back(std::abs(a.depth[i] - b.depth[i]) / a.depth[i]);
    else if (std::isfinite(a.depth[i]) != std::isfinite(b.depth[i]))
      ++differing;
  }
  EXPECT_GT(lit, kSize * kSize / 10) << "the scene is in view";
  EXPECT_LE(differing, kSize * kSize / 1000) << name(g);  // a few edge pixels at most
  // Hyperbolic entries 12 radii out are ~e^12 / 2, so even the double product V * C carries
  // ~e^24 * 1e-16 = 3e-6 (float32 composition: ~e^24 * 6e-8, i.e. garbage). Grazing silhouettes
  // amplify a sub-pixel shift: hence the median and the 99th percentile.
  ASSERT_FALSE(depth_errors.empty());
  std::sort(depth_errors.begin(), depth_errors.end());
  EXPECT_LT(depth_errors[depth_errors.size() * 99 / 100], 1e-4) << name(g);
  EXPECT_LT(depth_errors[depth_errors.size() / 2], 1e-5) << name(g);
}

INSTANTIATE_TEST_SUITE_P(Geometries, FarAway,
                         ::testing::Values(Geometry::euclidean, Geometry::hyperbolic,
                                           Geometry::elliptic, Geometry::spherical),
                         [](const auto& info) { return std::string(geometry_name(info.param)); });

// ---------------------------------------------------------------------------------------------
// Looking back: elliptic space shows the antipodal image of what is in front (at pi - d along
// the ray, same angular size); spherical space shows it the long way round (at 2 pi - d).

TEST_F(RenderTest, LookingBackShowsTheAntipodalImage) {
  const double R = 1.5, r = 0.3, d = 1.0;
  const Isometry back = rotation({0, 1, 0, 0});  // half a turn about y
  for (Geometry g : {Geometry::elliptic, Geometry::spherical, Geometry::hyperbolic}) {
    Scene s = curved_scene(g, R);
    add_node(s, add_sphere(s, r, add_material(s, 1, 1, 1)), move(g, {0, 0, -d}));
    View view = origin_camera(g);
    view.world_from_camera = back;
    const Image image = render(s, view, settings(Shading::unlit, 4, true));
    const double centre = image.depth_at(kSize / 2, kSize / 2);
    if (g == Geometry::hyperbolic) {
      EXPECT_EQ(covered_area(image), 0) << "nothing behind in hyperbolic space";
      continue;
    }
    const double expected_path = (g == Geometry::elliptic ? kPi - d - r : 2 * kPi - d - r) * R;
    EXPECT_NEAR(centre, expected_path, 2e-3 * R) << name(g);
    // The same angular radius as the direct image: sin(pi - d) = |sin(2 pi - d)| = sin d.
    const double expected = pixels_of_angle(angular_radius(g, r, d), kFov, kSize);
    EXPECT_NEAR(std::sqrt(covered_area(image) / kPi), expected, 1.0) << name(g);
  }
}

TEST_F(RenderTest, EveryObjectIsSeenTwiceInFrontAndBehind) {
  // Elliptic: an object behind the eye at distance d appears in front at pi - d. Spherical: at
  // 2 pi - d, in the far half of the depth range, behind everything in the first pass.
  const double r = 0.25, d = 1.2;
  for (Geometry g : {Geometry::elliptic, Geometry::spherical}) {
    Scene s = curved_scene(g, 1.0);
    add_node(s, add_sphere(s, r, add_material(s, 1, 1, 1)), move(g, {0, 0, d}));  // behind
    const Image image = render(s, origin_camera(g), settings(Shading::unlit, 1, true));
    const double expected_path = g == Geometry::elliptic ? kPi - d - r : 2 * kPi - d - r;
    EXPECT_NEAR(image.depth_at(kSize / 2, kSize / 2), expected_path, 2e-3) << name(g);
  }
  // Spherical: a sphere in front at d hides its own long-way image and one seen the long way.
  Scene s = curved_scene(Geometry::spherical, 1.0);
  add_node(s, add_sphere(s, 0.3, add_material(s, 1, 1, 1)),
           move(Geometry::spherical, {0, 0, -1.0}));
  add_node(s, add_sphere(s, 0.6, add_material(s, 1, 1, 1)), move(Geometry::spherical, {0, 0, 1.0}));
  const Image image =
      render(s, origin_camera(Geometry::spherical), settings(Shading::unlit, 1, true));
  EXPECT_NEAR(image.depth_at(kSize / 2, kSize / 2), 1.0 - 0.3, 2e-3);
  // Off the small sphere (angular radius 0.36) but on the big one's long-way image (0.74): the
  // ray at angle theta meets it at the first t in (pi, 2 pi) of the spherical law of cosines
  // cos r = cos t cos tc + sin t sin tc cos theta, with the centre at tc = 2 pi - 1.
  const double theta = 0.45;
  const int x = kSize / 2 + int(std::lround(pixels_of_angle(theta, kFov, kSize)));
  const double pixel_theta = std::atan(((x + 0.5) / kSize * 2 - 1) * std::tan(kFov / 2));
  const double tc = 2 * kPi - 1.0;
  double t = kPi;
  auto f = [&](double u) {
    return std::cos(u) * std::cos(tc) + std::sin(u) * std::sin(tc) * std::cos(pixel_theta) -
           std::cos(0.6);
  };
  while (t < 2 * kPi && f(t) < 0) t += 1e-5;
  EXPECT_NEAR(image.depth_at(x, kSize / 2), t, 2e-3);
}

// ---------------------------------------------------------------------------------------------
// The lit falloff of a point light: radiance = (kd + ks) I cos / (R^2 a), a = sinh^2 d (H),
// sin^2 d (E), d^2 (Euclidean), at a plane facing the light (roughness 1: the specular lobe is
// constant, ks = 0.04 for a dielectric).

class Falloff : public RenderTest, public ::testing::WithParamInterface<Geometry> {};

TEST_P(Falloff, FollowsTheAttenuationOfTheGeometry) {
  const Geometry g = GetParam();
  const double R = 2.0, D = 1.3, intensity = 3.0;
  for (double s_light : {0.2, 0.5, 0.9}) {
    Scene s = curved_scene(g, R);
    add_node(s, add_plane(s, 1.0, add_material(s, 1, 1, 1)), move(g, {0, 0, -D}));
    add_point_light(s, move(g, {0, 0, -(D - s_light)}), intensity);
    const Image image = render(s, origin_camera(g), settings(Shading::lit, 1));
    double a = s_light * s_light;
    if (g == Geometry::hyperbolic) a = std::sinh(s_light) * std::sinh(s_light);
    if (g == Geometry::elliptic || g == Geometry::spherical)
      a = std::sin(s_light) * std::sin(s_light);
    const double expected = 1.04 * intensity / (R * R * a);
    const double got = image.pixel(kSize / 2, kSize / 2)[0];
    EXPECT_NEAR(got / expected, 1.0, 0.01) << name(g) << " light at " << s_light;
    // The Euclidean law would be this far off (beyond the tolerance) in curved space.
    if (g != Geometry::euclidean && s_light > 0.4) {
      EXPECT_GT(std::abs(a / (s_light * s_light) - 1), 0.03);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Geometries, Falloff,
                         ::testing::Values(Geometry::euclidean, Geometry::hyperbolic,
                                           Geometry::elliptic, Geometry::spherical),
                         [](const auto& info) { return std::string(geometry_name(info.param)); });

}  // namespace
}  // namespace curvify::testing
