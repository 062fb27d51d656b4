// Shared by the refinements (adaptive, uniform, lines): the one blend of positions and the one
// budget error.
#include "convert_internal.h"

namespace curvify {

namespace convert_detail {

void throw_over_triangle_budget(const std::string& what, std::size_t limit, const char* unit) {
  throw Error(ErrorKind::budget, {},
              what + " needs more than " + std::to_string(limit) + " " + unit, Limit::triangles);
}

}  // namespace convert_detail

Vec3 blend_position(const Vec3& p0, const Vec3& p1, const Vec3& p2, double w1, double w2) {
  const Vec3 r = p0 + (p1 - p0) * w1 + (p2 - p0) * w2;
  return convert_detail::canonical_zero(convert_detail::round_to_float(r));
}

}  // namespace curvify
