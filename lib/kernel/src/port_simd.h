// The vectorized porting loops (port_avx2.cpp, port_avx512.cpp, each compiled for its own
// instruction set) and what port.cpp hands them. Plain pointers and no inline functions of
// kernel.h: an inline function compiled with -mavx512f in those files could be the copy the
// linker keeps for the whole program, which would then fault on a CPU without it.
#pragma once

#include <cstddef>

namespace curvify::detail::simd {

enum class Curve { flat, spherical, hyperbolic };
enum class Rule { none, normal, tangent };

// The scalar rule for one element whose vector came out zero (the antipode, S = 0): writes the
// unit direction V for P, E with the given d2 = P . P and S (port.cpp's differential_direction).
using FixDirection = void (*)(Rule rule, const double* P, const double* E, double d2, double S,
                              double* V);

// n positions (x, y, z) and, unless rule is none, n vectors; n points (x, y, z, w) out and n
// ported vectors. L is the curvature sign.
struct PortJob {
  Curve curve = Curve::flat;
  Rule rule = Rule::none;
  double L = 0;
  const double* positions = nullptr;
  const double* vectors = nullptr;
  double* out_points = nullptr;
  double* out_vectors = nullptr;
  std::size_t n = 0;
  FixDirection fix = nullptr;
};

void port_avx2(const PortJob& job);
void port_avx512(const PortJob& job);

}  // namespace curvify::detail::simd
