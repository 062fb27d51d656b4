// Byte sizes on the command line (--max-memory 512M): parsing and printing.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace curvify::tool {

// "4096", "512K", "512M", "1.5G", "2T" (binary units; "MiB", "MB", "m" mean the same);
// nullopt when malformed, zero, or beyond 2^64.
std::optional<std::uint64_t> parse_byte_size(std::string_view text);

// "4 GiB", "512 MiB", "1536 KiB" when the size is a whole number of such units, else bytes.
std::string format_byte_size(std::uint64_t bytes);

}  // namespace curvify::tool
