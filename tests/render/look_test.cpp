// The look of a preview as docs/viewer.md specifies it, so that another renderer can match it:
// the ACES filmic curve the shader applies, the default light rig's irradiance in every
// geometry (and that a file's own lights replace it), and the auto exposure rule.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scenes.h"

namespace curvify::testing {
namespace {

constexpr int kSize = 33;  // odd: a pixel at the centre

class Look : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  }
};

RenderSettings settings() {
  RenderSettings s;
  s.width = s.height = kSize;
  s.samples = 1;
  s.background = {0, 0, 0, 1};
  s.ambient = 0;
  return s;
}

const float* centre(const Image& image) {
  return image.pixel(kSize / 2, kSize / 2);
}

// The shader's tone map is aces_filmic: a glowing plane (black metal: it reflects nothing) of
// emission e times the exposure comes out as aces_filmic(exposure e), to half-float precision.
TEST_F(Look, ShaderToneMapIsTheDocumentedCurve) {
  const Geometry g = Geometry::hyperbolic;
  Scene s = curved_scene(g, 1.0);
  const int glow = add_material(s, 0, 0, 0);
  s.document.materials[std::size_t(glow)].pbrMetallicRoughness.metallicFactor = 1;
  s.document.materials[std::size_t(glow)].emissiveFactor = {1.0, 0.5, 0.2};
  add_node(s, add_plane(s, 1.0, glow, 2), move(g, {0, 0, -1}));
  const PosedScene posed = pose_scene(s);
  Renderer renderer(s);
  RenderSettings rs = settings();
  rs.tone_map = ToneMap::aces_filmic;
  for (double exposure : {0.05, 0.3, 1.0, 4.0, 40.0}) {
    rs.exposure = exposure;
    const Image image = renderer.render(posed, camera(Isometry{}, 1.0, 0.05, 5), rs);
    const std::array<double, 3> expected = aces_filmic({exposure, 0.5 * exposure, 0.2 * exposure});
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(centre(image)[c], expected[std::size_t(c)], 2e-3 * (1 + expected[std::size_t(c)]))
          << "exposure " << exposure << " channel " << c;
  }
}

TEST(ToneMap, ClampsAndSaturates) {
  EXPECT_EQ(aces_filmic({0, 0, 0}), (std::array<double, 3>{0, 0, 0}));
  double last = 0;
  for (double x = 0.01; x < 20; x *= 1.3) {  // grey stays grey and rises
    const std::array<double, 3> y = aces_filmic({x, x, x});
    EXPECT_NEAR(y[0], y[1], 1e-3);
    EXPECT_NEAR(y[1], y[2], 1e-3);
    EXPECT_GE(y[1], last);
    last = y[1];
  }
  EXPECT_EQ(aces_filmic({16, 16, 16})[1], 1.0);  // white clips at about 15.4
  EXPECT_LT(aces_filmic({14, 14, 14})[1], 1.0);
}

// The documented half-angle beta of the cap that the eye sees of the ball filling the view.
double beta(Geometry g, double f, double yfov) {
  const double k = std::sin(yfov / 2);
  if (g == Geometry::hyperbolic)
    return std::acos(std::tanh(std::asinh(k * std::sinh(f))) / std::tanh(f));
  if (g == Geometry::euclidean) return std::acos(k);
  return std::acos(std::tan(std::asin(k * std::sin(f))) / std::tan(f));
}

// Without lights of its own, a white plane facing the eye at the focus distance f is lit by the
// key and the fill, each at distance f from its centre at angles kKeySpread beta and
// kFillSpread beta from its normal: radiance 1.04 (cos(kKeySpread beta) + kFillShare
// cos(kFillSpread beta)) at the centre (roughness 1: kd + ks = 1.04), in every geometry. A light
// of the file's own replaces the rig.
TEST_F(Look, DefaultRigLightsTheSubjectInEveryGeometry) {
  for (Geometry g :
       {Geometry::euclidean, Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
    SCOPED_TRACE(geometry_name(g));
    const double R = 2.0, f = 1.2, yfov = 0.8;
    Scene s = curved_scene(g, R);
    add_node(s, add_plane(s, 1.2, add_material(s, 1, 1, 1), 8), move(g, {0, 0, -f}));
    View view = camera(Isometry{}, yfov, 0.05,
                       g == Geometry::euclidean || g == Geometry::hyperbolic ? 5 : 3);
    view.focus = f;
    const PosedScene posed = pose_scene(s);
    Renderer renderer(s);
    const Image image = renderer.render(posed, view, settings());
    const double b = beta(g, f, yfov);
    const double expected =
        1.04 * (std::cos(kKeySpread * b) + kFillShare * std::cos(kFillSpread * b));
    EXPECT_NEAR(centre(image)[0] / expected, 1.0, 0.01);
    const std::vector<Light> rig = default_lights(posed, view);
    ASSERT_EQ(rig.size(), 2u);
    const Point4 subject = exp_map(g, Vec3{0, 0, -f});
    for (const Light& l : rig) EXPECT_NEAR(distance(g, l.position, subject), f, 1e-9);

    // A lamp of the file's own 0.5 in front of the plane: only it lights the plane.
    add_point_light(s, move(g, {0, 0, -(f - 0.5)}), 2.0);
    Renderer own(s);
    const Image lamp = own.render(pose_scene(s), view, settings());
    const double a = g == Geometry::hyperbolic  ? std::sinh(0.5) * std::sinh(0.5)
                     : g == Geometry::euclidean ? 0.25
                                                : std::sin(0.5) * std::sin(0.5);
    EXPECT_NEAR(centre(lamp)[0] / (1.04 * 2.0 / (R * R * a)), 1.0, 0.01);
  }
}

// The rule: kExposureKey over the kMeterPercentile-th luminance (nearest rank) of the pixels at
// least half covered; 1 when there are none.
TEST(AutoExposure, NinetyFifthPercentileOfTheCoveredPixels) {
  Image image;
  image.width = 20;
  image.height = 10;
  image.rgba.assign(200 * 4, 0.0f);
  for (int i = 0; i < 100; ++i) {  // covered: luminance i + 1 (grey), in a shuffled order
    const int k = (i * 37) % 100;
    for (int c = 0; c < 3; ++c) image.rgba[std::size_t(k) * 4 + std::size_t(c)] = float(i + 1);
    image.rgba[std::size_t(k) * 4 + 3] = 1;
  }
  for (int i = 100; i < 200; ++i) {  // a quarter covered, very bright: left out
    for (int c = 0; c < 3; ++c) image.rgba[std::size_t(i) * 4 + std::size_t(c)] = 1000;
    image.rgba[std::size_t(i) * 4 + 3] = 0.25f;
  }
  EXPECT_NEAR(exposure_of(image), kExposureKey / 95.0, 1e-12);
  for (float& v : image.rgba) v = 0;
  EXPECT_EQ(exposure_of(image), 1.0);
}

TEST_F(Look, AutoExposureMetersALowResolutionPass) {
  const Geometry g = Geometry::elliptic;
  Scene s = curved_scene(g, 1.0);
  add_node(s, add_sphere(s, 0.3, add_material(s, 0.5, 0.5, 0.5), 48, 24), move(g, {0, 0, -1}));
  add_point_light(s, move(g, {0.3, 0.3, -0.3}), 1.0);
  const PosedScene posed = pose_scene(s);
  Renderer renderer(s);
  const View view = camera(Isometry{}, 0.8, 0.05, 3);
  RenderSettings rs = settings();
  rs.width = 200;
  rs.height = 100;
  rs.samples = 4;
  rs.fog_distance = 0.5;
  rs.tone_map = ToneMap::aces_filmic;
  // By hand: 64 x 32, one sample, linear, transparent background, no fog.
  RenderSettings meter = settings();
  meter.width = 64;
  meter.height = 32;
  meter.background = {0, 0, 0, 0};
  const double by_hand = exposure_of(renderer.render(posed, view, meter));
  EXPECT_EQ(auto_exposure(renderer, posed, view, rs), by_hand);
  EXPECT_TRUE(by_hand > 0 && by_hand != 1.0) << by_hand;  // measured, not the fallback
  rs.shading = Shading::unlit;
  EXPECT_EQ(auto_exposure(renderer, posed, view, rs), 1.0);
}

}  // namespace
}  // namespace curvify::testing
