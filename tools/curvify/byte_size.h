// Byte sizes in messages (the --max-memory budget).
#pragma once

#include <cstdint>
#include <string>

namespace curvify::tool {

// "4 GiB", "512 MiB", "1536 KiB" when the size is a whole number of such units, else bytes
// (parsing is CLI11's AsSizeValue, main.cpp).
std::string format_byte_size(std::uint64_t bytes);

}  // namespace curvify::tool
