// How a preview looks: the default light rig, auto exposure and the ACES filmic tone map. Every
// constant here is in docs/viewer.md ("Light rig", "Exposure and tone mapping"), so another
// renderer (the web viewer) can reproduce the images.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "curvify/render.h"

namespace curvify {

namespace {

constexpr double kDegree = std::numbers::pi / 180;

// The half-angle beta, at the subject, of the cap of a ball seen from distance f, for the ball
// that fills the vertical field of view: s(r) = sin(yfov / 2) s(f), cos beta = t(r) / t(f)
// (s, t = sinh, tanh; sin, tan; identity). A light at distance f lights a cap of the same size
// around its own direction: hyperbolic caps shrink fast with distance (beta = 35 degrees at
// f = 1.9, 6 at 4), so rig lights stay within a fraction of beta of the view direction.
double visible_cap(Geometry g, double f, double yfov) {
  const double k = std::sin(0.5 * yfov);
  double ratio = 0;
  switch (g) {
    case Geometry::hyperbolic:
      ratio = std::tanh(std::asinh(k * std::sinh(f))) / std::tanh(f);
      break;
    case Geometry::elliptic:
    case Geometry::spherical: {
      if (f >= std::numbers::pi / 2) return std::numbers::pi / 2;  // tan f: no bound left
      ratio = std::tan(std::asin(k * std::sin(f))) / std::tan(f);
      break;
    }
    case Geometry::euclidean:
      ratio = k;
      break;
  }
  return std::acos(std::clamp(ratio, 0.0, 1.0));
}

struct RigLight {
  double spread;      // angle from the view direction at the subject, as a fraction of beta
  double around;      // degrees counter-clockwise from the camera's right, seen by the camera
  double irradiance;  // at the subject, from a light facing it
};
constexpr RigLight kKey{kKeySpread, 120, 1.0};           // upper left
constexpr RigLight kFill{kFillSpread, -15, kFillShare};  // right, a little below

}  // namespace

std::vector<Light> default_lights(const PosedScene& posed, const View& view) {
  const Geometry g = posed.geometry;
  const double R = posed.radius;
  const double f = std::max(view.focus, 1e-6);
  const double beta = visible_cap(g, f, view.yfov);
  // The subject, and the frame there that the camera's frame transports to along the view axis
  // (+z points back to the eye).
  const Isometry at_subject = view.world_from_camera * translation(g, exp_map(g, Vec3{0, 0, -f}));
  // The attenuation of a light at distance f (sin^2 f, sinh^2 f, f^2) in source units squared.
  const double a = attenuation(g, origin(), exp_map(g, Vec3{0, 0, f})) * R * R;
  std::vector<Light> lights;
  for (const RigLight& r : {kKey, kFill}) {
    const double gamma = r.spread * beta, around = r.around * kDegree;
    const Vec3 u{std::sin(gamma) * std::cos(around), std::sin(gamma) * std::sin(around),
                 std::cos(gamma)};
    Light l;
    l.type = Light::Type::point;
    l.intensity = r.irradiance * a;
    l.position = at_subject * exp_map(g, u * f);
    l.direction = at_subject * Tangent4{{0, 0, -1, 0}};
    lights.push_back(l);
  }
  return lights;
}

std::array<double, 3> aces_filmic(const std::array<double, 3>& c) {
  // Stephen Hill's fit (sRGB -> ACES AP1 with the RRT saturation, the RRT + ODT curve, back to
  // sRGB with the ODT saturation), as three.js's ACESFilmicToneMapping with its 1 / 0.6 scale.
  // Row-major here; the shader writes the same matrices column by column.
  constexpr double in[3][3] = {
      {0.59719, 0.35458, 0.04823}, {0.07600, 0.90834, 0.01566}, {0.02840, 0.13383, 0.83777}};
  constexpr double out[3][3] = {
      {1.60475, -0.53108, -0.07367}, {-0.10208, 1.10813, -0.00605}, {-0.00327, -0.07276, 1.07602}};
  double v[3], fitted[3];
  for (int i = 0; i < 3; ++i) v[i] = (in[i][0] * c[0] + in[i][1] * c[1] + in[i][2] * c[2]) / 0.6;
  for (int i = 0; i < 3; ++i) {
    const double a = v[i] * (v[i] + 0.0245786) - 0.000090537;
    const double b = v[i] * (0.983729 * v[i] + 0.4329510) + 0.238081;
    fitted[i] = a / b;
  }
  std::array<double, 3> r;
  for (int i = 0; i < 3; ++i)
    r[std::size_t(i)] =
        std::clamp(out[i][0] * fitted[0] + out[i][1] * fitted[1] + out[i][2] * fitted[2], 0.0, 1.0);
  return r;
}

double exposure_of(const Image& linear) {
  std::vector<double> luminance;
  const std::size_t n = std::size_t(linear.width) * std::size_t(linear.height);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = &linear.rgba[i * 4];
    if (p[3] < 0.5f) continue;
    luminance.push_back(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]);
  }
  if (luminance.empty()) return 1;
  // Nearest rank: the smallest value with at least kMeterPercentile of the values at or below.
  const std::size_t rank = std::size_t(std::ceil(kMeterPercentile * double(luminance.size()))) - 1;
  std::nth_element(luminance.begin(), luminance.begin() + std::ptrdiff_t(rank), luminance.end());
  const double y = luminance[rank];
  return y > 0 && std::isfinite(y) ? kExposureKey / y : 1;
}

double auto_exposure(Renderer& renderer, const PosedScene& posed, const View& view,
                     const RenderSettings& settings) {
  if (settings.shading != Shading::lit) return 1;
  RenderSettings meter = settings;
  const double scale =
      std::min(1.0, double(kMeterSize) / double(std::max(settings.width, settings.height)));
  meter.width = std::max(1, int(std::lround(settings.width * scale)));
  meter.height = std::max(1, int(std::lround(settings.height * scale)));
  meter.samples = 1;
  meter.background = {0, 0, 0, 0};
  meter.exposure = 1;
  meter.tone_map = ToneMap::linear;
  meter.fog_distance = 0;
  meter.depth_aov = false;
  return exposure_of(renderer.render(posed, view, meter));
}

}  // namespace curvify
