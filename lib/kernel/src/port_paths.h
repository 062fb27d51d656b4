// The batched porting's code paths: scalar (any CPU) and vectorized (AVX2, AVX-512; SLEEF's
// sin, cos and expm1), chosen once at run time from what the CPU has. Not part of the public
// API; the tests compare the paths.
#pragma once

#include <span>

#include "curvify/kernel.h"

namespace curvify::detail {

enum class PortPath { scalar, avx2, avx512 };
enum class PortRule { none, normal, tangent };

// Whether this build and this CPU can run the path (scalar always).
bool port_path_supported(PortPath path);
// The path the batched functions of kernel.h take: the widest supported one.
PortPath default_port_path();

// port_points (rule none; vectors and out_vectors are then ignored), port_points_and_normals or
// port_points_and_tangents on the given path, which must be supported.
void port_on(PortPath path, Geometry g, PortRule rule, std::span<const Vec3> positions,
             std::span<const Vec3> vectors, std::span<Vec4> out_points,
             std::span<Vec4> out_vectors);

}  // namespace curvify::detail
