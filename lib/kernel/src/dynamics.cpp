// Sect. 6 dynamics: fields of point sources (Eq. 31, 32), a manifold-preserving explicit step
// (Eq. 15 and 36) and the center of mass (Eq. 37 to 39).
#include <algorithm>

#include "internal.h"

namespace curvify {

Tangent4 field_direction(Geometry g, const Point4& at, const Point4& source) {
  return normalized(g, direction(g, at, source));
}

double field_strength(Geometry g, const Point4& at, const Point4& source, double charge) {
  // The flux of a point source spreads over a geodesic sphere of area 4 pi a(d) (erratum 6: the
  // paper's Unity code omits this).
  return charge / attenuation(g, at, source);
}

Particle integrate_step(Geometry g, const Particle& particle, const Tangent4& acceleration,
                        double dt) {
  const Vec4& p = particle.position.v;
  // Kick: forces are tangent in theory; project in case the caller's are not quite.
  const Vec4 v1 =
      particle.velocity.v + dt * project_to_tangent(g, particle.position, acceleration.v).v;
  if (!detail::is_curved(g)) {
    return {{{p.x + dt * v1.x, p.y + dt * v1.y, p.z + dt * v1.z, 1.0}}, {{v1.x, v1.y, v1.z, 0.0}}};
  }
  // Drift along the geodesic with speed s (Eq. 15): p(t) = p c(s t) + u s(s t), whose velocity is
  // the parallel-carried v1: v(t) = v1 c(s t) - L s^2 t (s(s t) / (s t)) p.
  const double L = curvature_sign(g);
  const double speed2 = std::max(0.0, metric_dot(g, v1, v1));
  const double tau = std::sqrt(speed2) * dt;
  const double c = detail::cos_l(L, tau), sc = detail::sinc_l(L, tau);
  const Vec4 p1 = c * p + (dt * sc) * v1;
  const Vec4 v2 = c * v1 - (L * speed2 * dt * sc) * p;
  // Eq. 36 (erratum 5: "P" there is this p): remove the rounding drift.
  const Point4 position = project_to_geometry(g, p1);
  return {position, project_to_tangent(g, position, v2)};
}

Point4 center_of_mass(Geometry g, std::span<const Point4> points, std::span<const double> weights) {
  if (points.empty()) return origin();
  // The critical point of sum m_i <q_i, c>^2 on <c, c> = L (Eq. 39) is approximated, as Eq. 37
  // suggests, by the weighted sum projected back onto the geometry.
  Vec4 sum;
  double total = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    const double m = i < weights.size() ? weights[i] : 1.0;  // empty: all 1
    Vec4 q = points[i].v;
    if (g == Geometry::elliptic && dot4(q, points[0].v) < 0) q = -q;
    sum = sum + m * q;
    total += m;
  }
  if (!detail::is_curved(g)) return {sum / total};
  if (dot4(sum, sum) == 0) return origin();
  return project_to_geometry(g, sum);
}

}  // namespace curvify
