// The porting loop on AVX-512 (8 doubles a vector), SLEEF's sincos and expm1 for AVX-512F.
// Compiled with -mavx512f -mavx512dq -ffp-contract=off; called only where the CPU has both.
#include <immintrin.h>
#include <sleef.h>

#include "port_simd_kernel.h"

namespace curvify::detail::simd {
namespace {

struct Avx512 {
  using V = __m512d;
  using M = __mmask8;
  static constexpr int kLanes = 8;
  static V set1(double x) { return _mm512_set1_pd(x); }
  // (maskz: GCC 12 warns of the undefined pass-through operand of _mm512_sqrt_pd.)
  static V sqrt(V a) { return _mm512_maskz_sqrt_pd(0xFF, a); }
  static V abs(V a) { return _mm512_abs_pd(a); }
  static M lt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static M gt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static M ngt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_NGT_UQ); }
  static M neq(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ); }
  static M mand(M a, M b) { return static_cast<M>(a & b); }
  // m ? a : b, lane by lane.
  static V select(M m, V a, V b) { return _mm512_mask_blend_pd(m, b, a); }
  static unsigned bits(M m) { return m; }
  static V load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, V a) { _mm512_storeu_pd(p, a); }
  static void sincos(V h, V& s, V& c) {
    const Sleef___m512d_2 r = Sleef_sincosd8_u10avx512f(h);
    s = r.x, c = r.y;
  }
  static V expm1(V h) { return Sleef_expm1d8_u10avx512f(h); }

  // 8 (x, y, z) triples -> one vector of each coordinate.
  static void load3(const double* p, V& x, V& y, V& z) {
    const V a = _mm512_loadu_pd(p), b = _mm512_loadu_pd(p + 8), c = _mm512_loadu_pd(p + 16);
    const auto pick = [&](__m512i from_ab, __m512i from_c) {
      return _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, from_ab, b), from_c, c);
    };
    x = pick(_mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0),
             _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13));
    y = pick(_mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0),
             _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14));
    z = pick(_mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0),
             _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15));
  }
  // One vector of each coordinate -> 8 (x, y, z, w) quadruples.
  static void store4(double* p, V x, V y, V z, V w) {
    const __m512i lo = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11);
    const __m512i hi = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
    const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
    const __m512i second = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    const V xy_lo = _mm512_permutex2var_pd(x, lo, y), zw_lo = _mm512_permutex2var_pd(z, lo, w);
    const V xy_hi = _mm512_permutex2var_pd(x, hi, y), zw_hi = _mm512_permutex2var_pd(z, hi, w);
    _mm512_storeu_pd(p, _mm512_permutex2var_pd(xy_lo, first, zw_lo));
    _mm512_storeu_pd(p + 8, _mm512_permutex2var_pd(xy_lo, second, zw_lo));
    _mm512_storeu_pd(p + 16, _mm512_permutex2var_pd(xy_hi, first, zw_hi));
    _mm512_storeu_pd(p + 24, _mm512_permutex2var_pd(xy_hi, second, zw_hi));
  }
};

}  // namespace

void port_avx512(const PortJob& job) {
  port_all<Avx512>(job);
}

}  // namespace curvify::detail::simd
