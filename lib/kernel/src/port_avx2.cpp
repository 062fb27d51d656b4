// The porting loop on AVX2 (4 doubles a vector), SLEEF's sincos and expm1 for AVX2.
// Compiled with -mavx2 -mfma -ffp-contract=off; called only where the CPU has both.
#include <immintrin.h>
#include <sleef.h>

#include "port_simd_kernel.h"

namespace curvify::detail::simd {
namespace {

struct Avx2 {
  using V = __m256d;
  using M = __m256d;
  static constexpr int kLanes = 4;
  static V set1(double x) { return _mm256_set1_pd(x); }
  static V sqrt(V a) { return _mm256_sqrt_pd(a); }
  static V abs(V a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
  static M lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  static M gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static M ngt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NGT_UQ); }
  static M neq(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
  static M mand(M a, M b) { return _mm256_and_pd(a, b); }
  // m ? a : b, lane by lane.
  static V select(M m, V a, V b) { return _mm256_blendv_pd(b, a, m); }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_pd(m)); }
  static V load(const double* p) { return _mm256_loadu_pd(p); }
  static void store(double* p, V a) { _mm256_storeu_pd(p, a); }
  static void sincos(V h, V& s, V& c) {
    const Sleef___m256d_2 r = Sleef_sincosd4_u10avx2(h);
    s = r.x, c = r.y;
  }
  static V expm1(V h) { return Sleef_expm1d4_u10avx2(h); }

  // 4 (x, y, z) triples -> one vector of each coordinate. In 128-bit halves the loads are
  // a = [x0 y0 | z0 x1], b = [y1 z1 | x2 y2], c = [z2 x3 | y3 z3].
  static void load3(const double* p, V& x, V& y, V& z) {
    const V a = _mm256_loadu_pd(p), b = _mm256_loadu_pd(p + 4), c = _mm256_loadu_pd(p + 8);
    const V u = _mm256_blend_pd(a, b, 0b1100);       // x0 y0 x2 y2
    const V v = _mm256_permute2f128_pd(a, c, 0x21);  // z0 x1 z2 x3
    const V w = _mm256_blend_pd(b, c, 0b1100);       // y1 z1 y3 z3
    x = _mm256_shuffle_pd(u, v, 0b1010);
    y = _mm256_shuffle_pd(u, w, 0b0101);
    z = _mm256_shuffle_pd(v, w, 0b1010);
  }
  // One vector of each coordinate -> 4 (x, y, z, w) quadruples (a 4 x 4 transpose).
  static void store4(double* p, V x, V y, V z, V w) {
    const V xy0 = _mm256_unpacklo_pd(x, y), xy1 = _mm256_unpackhi_pd(x, y);
    const V zw0 = _mm256_unpacklo_pd(z, w), zw1 = _mm256_unpackhi_pd(z, w);
    _mm256_storeu_pd(p, _mm256_permute2f128_pd(xy0, zw0, 0x20));
    _mm256_storeu_pd(p + 4, _mm256_permute2f128_pd(xy1, zw1, 0x20));
    _mm256_storeu_pd(p + 8, _mm256_permute2f128_pd(xy0, zw0, 0x31));
    _mm256_storeu_pd(p + 12, _mm256_permute2f128_pd(xy1, zw1, 0x31));
  }
};

}  // namespace

void port_avx2(const PortJob& job) {
  port_all<Avx2>(job);
}

}  // namespace curvify::detail::simd
