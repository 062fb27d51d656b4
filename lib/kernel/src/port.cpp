// Batched porting of vertices (Eq. 29) and normals (Eq. 30), the converter's hot path.
//
// Per vertex P (curved units), with the half-angle coefficients of detail::ExpCoefficients:
//   p = (S P, C),   n = T(p) (N, 0) = (N - L K P (P . N), -L S (P . N)),
// the closed form of Eq. 25 applied to (N, 0), so no matrix is built per vertex. T(p) is an
// isometry, so a unit N stays unit in the metric and <p, n> = 0 (erratum 3: the normal must be
// carried to the ported point, not only rotated).
#include <algorithm>

#include "internal.h"

namespace curvify {

namespace {

template <typename Coefficients>
void port_points_with(Coefficients coefficients, std::span<const Vec3> in, std::span<Vec4> out) {
  const size_t n = std::min(in.size(), out.size());
  for (size_t i = 0; i < n; ++i) {
    const Vec3 P = in[i];
    const detail::ExpCoefficients e = coefficients(dot(P, P));
    out[i] = {P.x * e.S, P.y * e.S, P.z * e.S, e.C};
  }
}

template <typename Coefficients>
void port_with_normals(double L, Coefficients coefficients, std::span<const Vec3> positions,
                       std::span<const Vec3> normals, std::span<Vec4> out_points,
                       std::span<Vec4> out_normals) {
  const size_t n = std::min({positions.size(), normals.size(), out_points.size(),
                             out_normals.size()});
  for (size_t i = 0; i < n; ++i) {
    const Vec3 P = positions[i];
    Vec3 N = normals[i];
    const double nn = dot(N, N);
    N = nn > 0 ? N * (1.0 / std::sqrt(nn)) : N;
    const detail::ExpCoefficients e = coefficients(dot(P, P));
    const double pn = dot(P, N);
    const double k = L * e.K * pn;
    out_points[i] = {P.x * e.S, P.y * e.S, P.z * e.S, e.C};
    out_normals[i] = {N.x - k * P.x, N.y - k * P.y, N.z - k * P.z, -L * e.S * pn};
  }
}

const auto spherical = [](double d2) { return detail::spherical_exp_coefficients(d2); };
const auto hyperbolic = [](double d2) { return detail::hyperbolic_exp_coefficients(d2); };
const auto euclidean = [](double) { return detail::ExpCoefficients{1.0, 1.0, 0.0}; };

}  // namespace

void port_points(Geometry g, std::span<const Vec3> positions_curved_units, std::span<Vec4> out) {
  switch (g) {
    case Geometry::euclidean: return port_points_with(euclidean, positions_curved_units, out);
    case Geometry::elliptic:
    case Geometry::spherical: return port_points_with(spherical, positions_curved_units, out);
    case Geometry::hyperbolic: return port_points_with(hyperbolic, positions_curved_units, out);
  }
}

void port_points_and_normals(Geometry g, std::span<const Vec3> positions,
                             std::span<const Vec3> normals, std::span<Vec4> out_points,
                             std::span<Vec4> out_normals) {
  const double L = curvature_sign(g);
  switch (g) {
    case Geometry::euclidean:
      return port_with_normals(L, euclidean, positions, normals, out_points, out_normals);
    case Geometry::elliptic:
    case Geometry::spherical:
      return port_with_normals(L, spherical, positions, normals, out_points, out_normals);
    case Geometry::hyperbolic:
      return port_with_normals(L, hyperbolic, positions, normals, out_points, out_normals);
  }
}

}  // namespace curvify
