// Cameras: framing the scene, the file's cameras, eye/target/up in source coordinates, and
// camera paths, all as curved isometries in double. The angular radius of a geodesic ball of
// radius r seen from distance d (docs/math.md) gives the framing distance.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "curvify/curved_space.h"
#include "curvify/render.h"

namespace curvify {

namespace {

constexpr double kPi = std::numbers::pi;

bool compact(Geometry g) {
  return g == Geometry::elliptic || g == Geometry::spherical;
}

// The distance at which a ball of radius r fills the half angle `half` (asin(sinh r / sinh d) =
// half and its spherical and Euclidean forms); compact spaces stop at the equator pi / 2.
double framing_distance(Geometry g, double r, double half) {
  const double s = std::sin(half);
  switch (g) {
    case Geometry::hyperbolic:
      return std::asinh(std::sinh(r) / s);
    case Geometry::elliptic:
    case Geometry::spherical:
      return std::sin(r) / s >= 1 || r >= kPi / 2 ? kPi / 2 : std::asin(std::sin(r) / s);
    case Geometry::euclidean:
      break;
  }
  return r / s;
}

// Near and far planes for an eye at distance `dist` from a ball of radius r.
void fit_depth(Geometry g, double dist, double r, View& view) {
  const double scale = std::max(dist, r);
  view.focus = std::max(dist, 1e-6);
  view.near = std::max((dist - r) * 0.5, 1e-3 * scale);
  if (compact(g)) {
    view.near = std::min(view.near, 0.1);
    view.far = kPi - view.near;
  } else {
    view.far = std::max(dist + 2 * r, 1.01 * view.near);
    view.far = std::min(view.far, 700.0);  // float camera coordinates overflow long before
  }
}

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double l = length(v);
  return l > 0 ? v / l : fallback;
}

}  // namespace

Bounds scene_bounds(const Scene& scene, const PosedScene& posed) {
  const Geometry g = posed.geometry;
  std::size_t total = 0;
  for (const Draw& d : posed.draws) {
    const auto& attributes =
        scene.document.meshes[std::size_t(d.mesh)].primitives[std::size_t(d.primitive)].attributes;
    total += scene.accessor(attributes.at(curved_space::kPosition4D)).count;
  }
  // The box of the points' log-map coordinates (the Euclidean picture), then its center as a
  // point and the largest geodesic distance from it.
  const std::size_t step = std::max<std::size_t>(1, total / 200000);
  std::vector<Point4> points;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Draw& d : posed.draws) {
    const auto& attributes =
        scene.document.meshes[std::size_t(d.mesh)].primitives[std::size_t(d.primitive)].attributes;
    const AccessorData& p4 = scene.accessor(attributes.at(curved_space::kPosition4D));
    for (std::size_t i = 0; i < p4.count; i += step) {
      const Point4 p = project_to_geometry(
          g,
          (d.world_from_stored * Point4{{p4.get(i, 0), p4.get(i, 1), p4.get(i, 2), p4.get(i, 3)}})
              .v);
      const Vec3 x = log_map(g, p);
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
      points.push_back(p);
    }
  }
  Bounds b;
  if (points.empty()) {
    b.center = origin();
    b.radius = 0.5;
    return b;
  }
  b.center = exp_map(g, (lo + hi) * 0.5);
  for (const Point4& p : points) b.radius = std::max(b.radius, distance(g, b.center, p));
  if (b.radius <= 0) b.radius = 1e-3;
  return b;
}

double framing_fov(const PosedScene& posed, const Bounds& bounds, double yfov, double aspect) {
  if (!compact(posed.geometry)) return yfov;
  // The half angle default_view frames with, and the one the bounds need: from the equator a
  // ball of radius r has angular radius r (and more from anywhere else).
  const double half = 0.5 * std::min(yfov, 2 * std::atan(std::tan(0.5 * yfov) * aspect));
  const double need = 1.02 * 1.05 * bounds.radius;
  if (need <= half) return yfov;
  const double wide = aspect >= 1 ? need : std::atan(std::tan(need) / aspect);
  return std::min(2 * wide, kMaxFramingFov);
}

View default_view(const PosedScene& posed, const Bounds& bounds, double yfov, double aspect) {
  const Geometry g = posed.geometry;
  const double half = 0.5 * std::min(yfov, 2 * std::atan(std::tan(0.5 * yfov) * aspect));
  const double dist = framing_distance(g, bounds.radius * 1.05, half);
  // From the front (+z) and a little above, like a modelling tool's home view.
  const Vec3 from_center = normalize(Vec3{0.5, 0.45, 1});
  const Point4 eye = exp_at(
      g, bounds.center, Tangent4{(transport_from_origin(g, bounds.center, from_center).v * dist)});
  const Tangent4 up = transport_from_origin(g, eye, Vec3{0, 1, 0});
  View view;
  view.world_from_camera = look_at(g, eye, bounds.center, up);
  view.yfov = yfov;
  fit_depth(g, dist, bounds.radius, view);
  return view;
}

View camera_view(const PosedScene& posed, const SceneCamera& camera, const Bounds& bounds) {
  const Geometry g = posed.geometry;
  View view;
  view.world_from_camera = camera.world_from_camera;
  view.yfov = camera.yfov;
  const double dist = distance(g, camera.world_from_camera * origin(), bounds.center);
  fit_depth(g, dist, bounds.radius, view);
  if (camera.znear > 0) view.near = camera.znear / posed.radius;
  if (camera.zfar > 0) view.far = camera.zfar / posed.radius;
  // A near plane written for a Euclidean scale can lie past the equator of a small compact
  // space, where the projection has no far side left: at most pi / 4 there (far pi - near).
  if (compact(g)) view.near = std::min(view.near, kPi / 4);
  if (compact(g)) view.far = std::min(view.far, kPi - view.near);
  view.far = std::max(view.far, 1.01 * view.near);
  return view;
}

View look_at_view(const PosedScene& posed, const Vec3& eye, const Vec3& target, const Vec3& up,
                  double yfov, const Bounds& bounds) {
  const Geometry g = posed.geometry;
  const double R = posed.radius;
  const Point4 e = exp_map(g, eye / R);
  const Point4 t = exp_map(g, target / R);
  View view;
  view.world_from_camera = look_at(g, e, t, transport_from_origin(g, e, unit_or(up, {0, 1, 0})));
  view.yfov = yfov;
  fit_depth(g, distance(g, e, bounds.center), bounds.radius, view);
  return view;
}

View orbit_view(const PosedScene& posed, const View& start, const Bounds& bounds, int k, int n) {
  const Geometry g = posed.geometry;
  // The rotation about the center's vertical axis: T(c) Rot_y(angle) T(c)^-1 fixes the center.
  const double angle = 2 * kPi * double(k) / double(std::max(n, 1));
  const Isometry to_center = translation(g, bounds.center);
  const Isometry turn = to_center * rotation(Quat{0, std::sin(angle / 2), 0, std::cos(angle / 2)}) *
                        inverse(g, to_center);
  View view = start;
  view.world_from_camera = turn * start.world_from_camera;
  return view;
}

View fly_view(const PosedScene& posed, const View& start, const Bounds& bounds, int k, int n) {
  const Geometry g = posed.geometry;
  const double dist = distance(g, start.world_from_camera * origin(), bounds.center);
  const double travelled = 2 * dist * double(k) / double(std::max(n, 1));
  // Moving along the camera's own -z is the translation in its frame: parallel transport.
  View view = start;
  view.world_from_camera =
      start.world_from_camera * translation(g, exp_map(g, Vec3{0, 0, -travelled}));
  view.near = std::max(1e-4, std::min(start.near, 1e-2 * bounds.radius));
  // The light rig's subject: the nearest part of the bounds, so flying close does not blind.
  const double now = distance(g, view.world_from_camera * origin(), bounds.center);
  view.focus = std::max(now - bounds.radius, 0.25 * bounds.radius);
  if (compact(g))
    view.far = kPi - view.near;
  else
    view.far = std::max(start.far, dist + 2 * bounds.radius);
  return view;
}

Mat4 projection_matrix(Geometry g, const View& view, double aspect) {
  return perspective(g, view.yfov, aspect, view.near, view.far);
}

}  // namespace curvify
