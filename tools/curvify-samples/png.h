// PNG encoding of the samples' procedural textures (8-bit RGB), by stb_image_write (libstb-dev,
// header only): deterministic, and no image library linked into the generator.
#pragma once

#include <cstdint>
#include <vector>

namespace curvify::samples {

// Encodes width x height RGB pixels (row-major, 3 bytes each) as a PNG file's bytes.
std::vector<std::uint8_t> encode_png_rgb(int width, int height,
                                         const std::vector<std::uint8_t>& rgb);

}  // namespace curvify::samples
