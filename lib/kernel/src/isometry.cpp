// Isometries: translation (Eq. 25 transposed), rotation, inverse (J M^T J), node placement,
// parallel transport from the origin (Eq. 30) and the isometry check.
#include <algorithm>

#include "internal.h"

namespace curvify {

namespace {

// The translation's 3x3 block is I - f u u^T and its w column/row come from q. Two equal ways to
// get f u u^T = L qv qv^T / (1 + qw):
//  - qw >= 0 or hyperbolic (qw >= 1): directly, 1 + qw >= 1 is well conditioned;
//  - spherical/elliptic qw < 0: 1 + qw loses digits as qw -> -1, but on S^3
//    |qv|^2 = (1 - qw)(1 + qw), so f = 1 - qw and u = qv / |qv|. The block then deviates from
//    orthogonality only by qw^2 + |qv|^2 - 1, not by that divided by (1 + qw)^2.
struct TranslationBlock {
  Vec3 u;
  double f;
};

TranslationBlock translation_block(double L, const Vec3& qv, double qw) {
  if (L > 0 && qw < 0) {
    const double s = length(qv);
    // The antipode itself: every direction gives an isometry taking g to -g; x is the one the
    // limit along x gives (diag(-1, 1, 1, -1), a rotation by pi in the xw-plane).
    if (s == 0) return {{1, 0, 0}, 1.0 - qw};
    return {qv / s, 1.0 - qw};
  }
  // f u u^T with u = qv (not unit) and f = L / (1 + qw); L = 0 gives the Euclidean identity.
  return {qv, L / (1.0 + qw)};
}

Isometry translation_from_block(double L, const TranslationBlock& b, const Vec3& qv, double qw) {
  Isometry T;
  Mat4& m = T.m;
  const double u[3] = {b.u.x, b.u.y, b.u.z};
  const double q[3] = {qv.x, qv.y, qv.z};
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row)
      m(row, col) = (row == col ? 1.0 : 0.0) - b.f * u[row] * u[col];
    m(3, col) = -L * q[col];  // last row -L qv^T
    m(col, 3) = q[col];       // last column q
  }
  m(3, 3) = qw;
  return T;
}

}  // namespace

Isometry translation(Geometry g, const Point4& q) {
  const double L = curvature_sign(g);
  const Vec3 qv = q.v.xyz();
  return translation_from_block(L, translation_block(L, qv, q.v.w), qv, q.v.w);
}

Isometry rotation(const Quat& r) {
  const double n = r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w;
  if (n == 0) return {};
  const double s = 2.0 / n;  // 2 / |r|^2 normalizes a non-unit quaternion
  const double x = r.x, y = r.y, z = r.z, w = r.w;
  Isometry R;
  Mat4& m = R.m;
  m(0, 0) = 1 - s * (y * y + z * z);
  m(0, 1) = s * (x * y - z * w);
  m(0, 2) = s * (x * z + y * w);
  m(1, 0) = s * (x * y + z * w);
  m(1, 1) = 1 - s * (x * x + z * z);
  m(1, 2) = s * (y * z - x * w);
  m(2, 0) = s * (x * z - y * w);
  m(2, 1) = s * (y * z + x * w);
  m(2, 2) = 1 - s * (x * x + y * y);
  return R;
}

Isometry inverse(Geometry g, const Isometry& M) {
  Isometry r;
  if (!detail::is_curved(g)) {
    // Rigid affine inverse: [A^T, -A^T t; 0, 1].
    for (int row = 0; row < 3; ++row) {
      double t = 0.0;
      for (int col = 0; col < 3; ++col) {
        r.m(row, col) = M.m(col, row);
        t -= M.m(col, row) * M.m(col, 3);
      }
      r.m(row, 3) = t;
      r.m(3, row) = 0.0;
    }
    r.m(3, 3) = 1.0;
    return r;
  }
  // M^T J M = J gives M^-1 = J M^T J: (J M^T J)_ij = J_i M_ji J_j.
  const double L = curvature_sign(g);
  const double J[4] = {1, 1, 1, L};
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) r.m(row, col) = J[row] * M.m(col, row) * J[col];
  return r;
}

Isometry node_isometry(Geometry g, const Vec3& translation_source, const Quat& rot, double radius) {
  const double L = curvature_sign(g);
  const Vec3 X = translation_source / radius;
  // T(exp(X)) straight from X (see detail::ExpCoefficients): f u u^T = L K X X^T with no
  // 1 / (1 + qw), so a node placed at distance pi (the antipode) keeps its direction.
  Isometry T;
  if (detail::is_curved(g)) {
    const detail::ExpCoefficients e = detail::exp_coefficients(g, dot(X, X));
    T = translation_from_block(L, {X, L * e.K}, X * e.S, e.C);
  } else {
    T = translation_from_block(0.0, {X, 0.0}, X, 1.0);
  }
  return T * rotation(rot);
}

Tangent4 transport_from_origin(Geometry g, const Point4& q, const Vec3& V) {
  // Eq. 30, T(q) (V, 0), without building the matrix:
  // xyz = V - f u (u . V), w = -L qv . V.
  const double L = curvature_sign(g);
  const Vec3 qv = q.v.xyz();
  const TranslationBlock b = translation_block(L, qv, q.v.w);
  const Vec3 xyz = V - b.u * (b.f * dot(b.u, V));
  return {{xyz.x, xyz.y, xyz.z, -L * dot(qv, V)}};
}

double check_isometry(Geometry g, const Isometry& M) {
  double worst = 0.0;
  if (!detail::is_curved(g)) {
    // J = diag(1, 1, 1, 0) is not preserved by translations; check rigidity instead.
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double s = 0.0;
        for (int k = 0; k < 3; ++k) s += M.m(k, i) * M.m(k, j);
        worst = std::max(worst, std::abs(s - (i == j ? 1.0 : 0.0)));
      }
      worst = std::max(worst, std::abs(M.m(3, i)));
    }
    return std::max(worst, std::abs(M.m(3, 3) - 1.0));
  }
  const double L = curvature_sign(g);
  const double J[4] = {1, 1, 1, L};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += M.m(k, i) * J[k] * M.m(k, j);
      worst = std::max(worst, std::abs(s - (i == j ? J[i] : 0.0)));
    }
  }
  return worst;
}

}  // namespace curvify
