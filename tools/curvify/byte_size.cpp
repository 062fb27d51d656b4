#include "byte_size.h"

namespace curvify::tool {

std::string format_byte_size(std::uint64_t bytes) {
  static const char* const units[] = {"TiB", "GiB", "MiB", "KiB"};
  for (int k = 0; k < 4; ++k) {
    const int shift = 10 * (4 - k);
    const std::uint64_t unit = std::uint64_t(1) << shift;
    if (bytes >= unit && bytes % unit == 0) return std::to_string(bytes >> shift) + " " + units[k];
  }
  return std::to_string(bytes) + " bytes";
}

}  // namespace curvify::tool
