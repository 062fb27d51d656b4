// Scenes far from the eye in hyperbolic space, 5 and 10 curvature radii out, through a
// narrow field of view (at distance d an object of size 1 spans about e^-d radians): visibility
// between two crossing planes, the lit radiance of a plane facing a point light, and the depth
// AOV, each against values worked out in double for every pixel. In camera space such points
// have coordinates ~ e^d / 2, so <p, p> cancels (lighting failed beyond ~8 R) and the standard
// projective depth resolved distance only to ~2^-24 sinh^2 d / near (crossing planes z-fought
// from ~5 R with a near plane of 0.01).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <ostream>

#include "test_scenes.h"

namespace curvify::testing {
namespace {

constexpr Geometry kH = Geometry::hyperbolic;
constexpr int kSize = 127;
constexpr double kNear = 0.01;  // curved units: small, as where z-fighting showed

// How far out the scene lies, and how far along its planes the view reaches (curved units):
// with reversed depth the resolution is ~2^-24 cosh^2 rho, rho the distance from the view axis.
struct Far {
  double distance, reach;
};
void PrintTo(const Far& f, std::ostream* os) {
  *os << f.distance << " out, reach " << f.reach;
}

class FarScene : public ::testing::TestWithParam<Far> {
 protected:
  void SetUp() override {
    std::string why;
    if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  }
};

// The unit direction of the ray through the centre of pixel (x, y), camera looking along -z.
Vec3 pixel_ray(int x, int y, double yfov) {
  const double t = std::tan(yfov / 2);
  const double nx = ((x + 0.5) / kSize * 2 - 1) * t, ny = (1 - (y + 0.5) / kSize * 2) * t;
  return normalize(Vec3{nx, ny, -1});
}

// Where the ray from the origin along `dir` meets the geodesic plane M * {z = 0}: the distance
// t with <gamma(t), m> = 0, m = M (0, 0, 1, 0) (tanh t = m_w / (dir . m_xyz)); nullopt when it
// misses, or meets the plane outside the piece |x|, |y| < a of add_plane.
std::optional<double> plane_hit(const Isometry& M, const Vec3& dir, double a) {
  const Vec4 m = (M * Tangent4{{0, 0, 1, 0}}).v;
  const double q = m.w / dot(dir, Vec3{m.x, m.y, m.z});
  if (!(q > 0 && q < 1)) return std::nullopt;
  const double t = std::atanh(q);
  const Vec3 local = log_map(kH, inverse(kH, M) * exp_map(kH, dir * t));
  if (std::abs(local.x) > a || std::abs(local.y) > a) return std::nullopt;
  return t;
}

// The field of view that shows the plane piece around M's origin out to in-plane distance u.
double fov_for(const Isometry& M, double u) {
  const Point4 p = M * exp_map(kH, Vec3{0, u, 0});
  return 2 * std::atan2(std::abs(p.v.y), -p.v.z);
}

RenderSettings settings(Shading shading, bool depth = false) {
  RenderSettings s;
  s.width = s.height = kSize;
  s.samples = 1;  // one sample a pixel, at its centre: compared with the ray through it
  s.background = {0, 0, 0, 1};
  s.shading = shading;
  s.ambient = 0;
  s.depth_aov = depth;
  return s;
}

// Two planes through the point D out on the axis, tilted by +-0.05 rad about x (the crossing line
// runs across the image's middle row), seen out to `reach` along them: every pixel whose two hits
// lie more than 2e-3 apart shows the nearer plane.
TEST_P(FarScene, CrossingPlanesShowTheNearerOne) {
  const auto [D, reach] = GetParam();
  Scene s = curved_scene(kH, 1.0);
  const int red = add_material(s, 1, 0, 0), green = add_material(s, 0, 1, 0);
  const double a = reach + 0.5, tilt = 0.05;
  const Isometry base = move(kH, {0, 0, -D});
  const Isometry A = base * rotation({std::sin(tilt / 2), 0, 0, std::cos(tilt / 2)});
  const Isometry B = base * rotation({-std::sin(tilt / 2), 0, 0, std::cos(tilt / 2)});
  add_node(s, add_plane(s, a, red, 12), A);
  add_node(s, add_plane(s, a, green, 12), B);
  const double yfov = fov_for(base, reach);
  Renderer renderer(s);
  const Image image = renderer.render(pose_scene(s), camera(Isometry{}, yfov, kNear, D + 5),
                                      settings(Shading::unlit));
  int checked = 0, wrong = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const Vec3 dir = pixel_ray(x, y, yfov);
      const std::optional<double> ta = plane_hit(A, dir, 0.95 * a),
                                  tb = plane_hit(B, dir, 0.95 * a);
      if (!ta || !tb || std::abs(*ta - *tb) < 2e-3) continue;
      const float* p = image.pixel(x, y);
      const bool red_shown = p[0] > 0.5f && p[1]<0.5f, green_shown = p[1]> 0.5f && p[0] < 0.5f;
      ++checked;
      if ((*ta < *tb && !red_shown) || (*tb < *ta && !green_shown)) ++wrong;
    }
  EXPECT_GT(checked, kSize * kSize / 2);
  EXPECT_EQ(wrong, 0) << "D = " << D << ": " << wrong << " of " << checked << " pixels";
}

// A white plane D out facing the eye, a point light 0.5 in front of it on the axis, roughness 0.5
// (a specular lobe that needs the view direction): radiance (kd cos + ks (s+8)/8 cos^s h cos) I /
// (R^2 sinh^2 d) at every pixel, within 1%; the depth AOV within 1e-5 relative.
TEST_P(FarScene, LitPlaneAndDepthMatchTheGeometry) {
  const auto [D, reach] = GetParam();
  const double R = 2.0, intensity = 3.0, s_light = 0.5;
  Scene s = curved_scene(kH, R);
  const double a = reach + 0.5;
  const Isometry M = move(kH, {0, 0, -D});
  add_node(s, add_plane(s, a, add_material(s, 1, 1, 1, 0.5), 32), M);
  const Isometry lamp = move(kH, {0, 0, -(D - s_light)});
  add_point_light(s, lamp, intensity);
  const double yfov = fov_for(M, reach);
  Renderer renderer(s);
  const Image image = renderer.render(pose_scene(s), camera(Isometry{}, yfov, kNear, D + 5),
                                      settings(Shading::lit, true));
  const Point4 light = lamp * origin();
  const Tangent4 normal{(M * Tangent4{{0, 0, 1, 0}}).v};
  const double alpha = 0.5 * 0.5, shininess = 2 / (alpha * alpha) - 2;
  int checked = 0;
  double worst = 0, worst_depth = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const Vec3 dir = pixel_ray(x, y, yfov);
      const std::optional<double> t = plane_hit(M, dir, 0.95 * a);
      if (!t) continue;
      const Point4 p = exp_map(kH, dir * *t);
      const Tangent4 to_light = direction(kH, p, light);
      const double att = metric_dot(kH, to_light.v, to_light.v);
      const Tangent4 l = normalized(kH, to_light), v = normalized(kH, direction(kH, p, origin()));
      const double cos_t = metric_dot(kH, normal.v, l.v);
      const Tangent4 h = normalized(kH, Tangent4{l.v + v.v});
      const double cos_h = std::max(metric_dot(kH, normal.v, h.v), 0.0);
      const double expected = (1 + 0.04 * (shininess + 8) / 8 * std::pow(cos_h, shininess)) *
                              cos_t * intensity / (R * R * att);
      const double peak = 1.04 * intensity / (R * R * std::sinh(s_light) * std::sinh(s_light));
      if (cos_t <= 0 || expected < 0.05 * peak) continue;
      ++checked;
      worst = std::max(worst, std::abs(image.pixel(x, y)[0] / expected - 1));
      worst_depth = std::max(worst_depth, std::abs(image.depth_at(x, y) / (*t * R) - 1));
    }
  EXPECT_GT(checked, 500);
  EXPECT_LT(worst, 0.01) << "D = " << D;
  EXPECT_LT(worst_depth, 1e-5) << "D = " << D;
}

INSTANTIATE_TEST_SUITE_P(Hyperbolic, FarScene,
                         ::testing::Values(Far{5, 1}, Far{10, 1}, Far{5, 3.5}),
                         [](const auto& info) {
                           return "radii_" + std::to_string(int(info.param.distance)) + "_reach_" +
                                  std::to_string(int(info.param.reach * 10));
                         });

}  // namespace
}  // namespace curvify::testing
