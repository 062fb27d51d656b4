#include "byte_size.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace curvify::tool {

std::optional<std::uint64_t> parse_byte_size(std::string_view text) {
  std::size_t digits = 0;
  while (digits < text.size() &&
         (std::isdigit(static_cast<unsigned char>(text[digits])) || text[digits] == '.'))
    ++digits;
  if (digits == 0 || digits > 30) return std::nullopt;
  const std::string number(text.substr(0, digits));
  char* end = nullptr;
  const double value = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size()) return std::nullopt;
  std::string unit;
  for (const char ch : text.substr(digits))
    unit += char(std::toupper(static_cast<unsigned char>(ch)));
  int shift = 0;
  if (!unit.empty()) {
    const std::string_view prefixes = "KMGT";
    const std::size_t p = prefixes.find(unit[0]);
    if (p == std::string_view::npos) {
      if (unit != "B") return std::nullopt;
    } else {
      shift = 10 * int(p + 1);
      const std::string_view rest = std::string_view(unit).substr(1);
      if (!rest.empty() && rest != "B" && rest != "IB") return std::nullopt;
    }
  }
  const double bytes = std::floor(std::ldexp(value, shift));
  if (!(bytes >= 1) || bytes >= std::ldexp(1.0, 64)) return std::nullopt;
  return std::uint64_t(bytes);
}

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
