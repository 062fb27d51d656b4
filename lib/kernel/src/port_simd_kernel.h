// The porting loop of port.cpp written once over an instruction set's lane operations (O, given
// by port_avx2.cpp and port_avx512.cpp; + - * / on GCC's and clang's vector types, a scalar
// operand broadcast). Each line does the scalar path's operations in its order (the files are
// compiled with -ffp-contract=off, so no multiply-add is fused either), so an element differs from
// the scalar path only by SLEEF's sin, cos and expm1 against libm's (both within 1 ulp). Every
// element goes through a full vector: the last few are copied into a zero-padded block, so no
// result depends on where a batch starts or ends.
#pragma once

#include <cstddef>

#include "port_simd.h"

namespace curvify::detail::simd {
namespace {

// internal.h's kSeriesLimit: below it sin(h)/h and sinh(h)/h come from their series.
constexpr double kSeriesLimit = 1e-3;

template <class O>
struct Coefficients {
  typename O::V S, C, K;
};

template <class O>
inline Coefficients<O> exp_coefficients(Curve curve, typename O::V d2) {
  using V = typename O::V;
  if (curve == Curve::flat) return {O::set1(1.0), O::set1(1.0), O::set1(0.0)};
  const V h = 0.5 * O::sqrt(d2);
  const V x2 = h * h;
  const V third = x2 * (1.0 / 6.0), twentieth = x2 * (1.0 / 20.0);
  const auto small = O::lt(h, O::set1(kSeriesLimit));
  V sh, ch, series;
  if (curve == Curve::spherical) {
    O::sincos(h, sh, ch);
    series = 1.0 - third * (1.0 - twentieth);
  } else {
    const V em = O::expm1(h);
    const V one_em = 1.0 + em;
    const V inv = 1.0 / one_em;
    sh = 0.5 * (em + em * inv);
    ch = 0.5 * (one_em + inv);
    series = 1.0 + third * (1.0 + twentieth);
  }
  const V sc = O::select(small, series, sh / h);
  const V two_sh2 = 2.0 * sh * sh;
  const V C = curve == Curve::spherical ? 1.0 - two_sh2 : 1.0 + two_sh2;
  return {sc * ch, C, 0.5 * sc * sc};
}

template <class O>
inline typename O::V dot3(typename O::V ax, typename O::V ay, typename O::V az, typename O::V bx,
                          typename O::V by, typename O::V bz) {
  return ax * bx + ay * by + az * bz;
}

// One block of O::kLanes elements (port.cpp's port_with_vectors, or port_points_with for
// Rule::none).
template <class O>
inline void port_block(const PortJob& job, const double* P3, const double* E3, double* out_p,
                       double* out_v) {
  using V = typename O::V;
  V px, py, pz;
  O::load3(P3, px, py, pz);
  const V d2 = dot3<O>(px, py, pz, px, py, pz);
  const Coefficients<O> e = exp_coefficients<O>(job.curve, d2);
  O::store4(out_p, px * e.S, py * e.S, pz * e.S, e.C);
  if (job.rule == Rule::none) return;

  V ex, ey, ez;
  O::load3(E3, ex, ey, ez);
  // differential_direction: the linear rule, then one normalization.
  const V pe = (dot3<O>(px, py, pz, ex, ey, ez) / d2);
  V vx, vy, vz;
  if (job.rule == Rule::normal) {
    const V sign = O::select(O::lt(e.S, O::set1(0.0)), O::set1(-1.0), O::set1(1.0));
    const V f = pe * (O::abs(e.S) - sign);
    vx = ex * sign + px * f, vy = ey * sign + py * f, vz = ez * sign + pz * f;
  } else {
    const V f = pe * (1.0 - e.S);
    vx = ex * e.S + px * f, vy = ey * e.S + py * f, vz = ez * e.S + pz * f;
  }
  const auto rule_applies = O::mand(O::gt(d2, O::set1(0.0)), O::neq(e.S, O::set1(1.0)));
  vx = O::select(rule_applies, vx, ex);
  vy = O::select(rule_applies, vy, ey);
  vz = O::select(rule_applies, vz, ez);
  const V vv = dot3<O>(vx, vy, vz, vx, vy, vz);
  const auto positive = O::gt(vv, O::set1(0.0));
  const V scale = 1.0 / O::sqrt(vv);
  vx = O::select(positive, vx * scale, vx);
  vy = O::select(positive, vy * scale, vy);
  vz = O::select(positive, vz * scale, vz);
  const auto degenerate =
      O::mand(O::ngt(vv, O::set1(0.0)), O::gt(dot3<O>(ex, ey, ez, ex, ey, ez), O::set1(0.0)));
  if (const unsigned lanes = O::bits(degenerate)) {
    // The antipode: the scalar rule, lane by lane, with this lane's d2 and S.
    double x[3][O::kLanes], d2s[O::kLanes], Ss[O::kLanes];
    O::store(x[0], vx), O::store(x[1], vy), O::store(x[2], vz);
    O::store(d2s, d2), O::store(Ss, e.S);
    for (int i = 0; i < O::kLanes; ++i) {
      if (!(lanes >> i & 1u)) continue;
      double V3[3];
      job.fix(job.rule, P3 + 3 * i, E3 + 3 * i, d2s[i], Ss[i], V3);
      x[0][i] = V3[0], x[1][i] = V3[1], x[2][i] = V3[2];
    }
    vx = O::load(x[0]), vy = O::load(x[1]), vz = O::load(x[2]);
  }
  const V pv = dot3<O>(px, py, pz, vx, vy, vz);
  const V k = job.L * e.K * pv;
  O::store4(out_v, vx - k * px, vy - k * py, vz - k * pz, -job.L * e.S * pv);
}

template <class O>
inline void port_all(const PortJob& job) {
  constexpr int W = O::kLanes;
  const bool vectors = job.rule != Rule::none;
  std::size_t i = 0;
  for (; i + W <= job.n; i += W)
    port_block<O>(job, job.positions + 3 * i, vectors ? job.vectors + 3 * i : nullptr,
                  job.out_points + 4 * i, vectors ? job.out_vectors + 4 * i : nullptr);
  const std::size_t rest = job.n - i;
  if (rest == 0) return;
  double P3[3 * W] = {}, E3[3 * W] = {}, p4[4 * W], v4[4 * W];
  for (std::size_t j = 0; j < 3 * rest; ++j) {
    P3[j] = job.positions[3 * i + j];
    if (vectors) E3[j] = job.vectors[3 * i + j];
  }
  port_block<O>(job, P3, E3, p4, v4);
  for (std::size_t j = 0; j < 4 * rest; ++j) {
    job.out_points[4 * i + j] = p4[j];
    if (vectors) job.out_vectors[4 * i + j] = v4[j];
  }
}

}  // namespace
}  // namespace curvify::detail::simd
