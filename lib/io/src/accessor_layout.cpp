// How accessor elements lie in a glTF buffer: `stride` bytes apart, and for matrices of 1-
// and 2-byte components with every column starting on a 4-byte boundary (glTF 2.0, 3.6.2.4
// "Data Alignment"). The scene keeps elements tightly packed; these convert between the two.
#include <cstring>

#include "io_internal.h"

namespace curvify::io {

namespace {

// Rows (= components per column) and columns of a matrix type whose columns need padding,
// or {0, 0} when the element needs none.
struct Columns {
  int rows = 0;
  int columns = 0;
  std::size_t column_stride = 0;
};

Columns padded_columns(int type, int component_type) {
  const int cs = component_size(component_type);
  if (type == TINYGLTF_TYPE_MAT2 && cs == 1) return {2, 2, 4};
  if (type == TINYGLTF_TYPE_MAT3 && cs == 1) return {3, 3, 4};
  if (type == TINYGLTF_TYPE_MAT3 && cs == 2) return {3, 3, 8};
  return {};
}

}  // namespace

std::size_t buffer_element_size(int type, int component_type) {
  const Columns c = padded_columns(type, component_type);
  if (c.rows > 0) return std::size_t(c.columns) * c.column_stride;
  return std::size_t(component_count(type)) * std::size_t(component_size(component_type));
}

void unpack_elements(const std::uint8_t* src, std::size_t stride, std::size_t count, int type,
                     int component_type, std::uint8_t* dst) {
  const std::size_t packed =
      std::size_t(component_count(type)) * std::size_t(component_size(component_type));
  const Columns c = padded_columns(type, component_type);
  if (c.rows == 0) {
    if (stride == packed) {
      if (count > 0) std::memcpy(dst, src, count * packed);
      return;
    }
    for (std::size_t i = 0; i < count; ++i) std::memcpy(dst + i * packed, src + i * stride, packed);
    return;
  }
  const std::size_t column_bytes =
      std::size_t(c.rows) * std::size_t(component_size(component_type));
  for (std::size_t i = 0; i < count; ++i)
    for (int col = 0; col < c.columns; ++col)
      std::memcpy(dst + i * packed + std::size_t(col) * column_bytes,
                  src + i * stride + std::size_t(col) * c.column_stride, column_bytes);
}

void pack_elements(const std::uint8_t* src, std::size_t count, int type, int component_type,
                   std::size_t stride, std::uint8_t* dst) {
  const std::size_t packed =
      std::size_t(component_count(type)) * std::size_t(component_size(component_type));
  const Columns c = padded_columns(type, component_type);
  if (c.rows == 0) {
    if (stride == packed) {
      if (count > 0) std::memcpy(dst, src, count * packed);
      return;
    }
    for (std::size_t i = 0; i < count; ++i) {
      std::memcpy(dst + i * stride, src + i * packed, packed);
      std::memset(dst + i * stride + packed, 0, stride - packed);
    }
    return;
  }
  const std::size_t column_bytes =
      std::size_t(c.rows) * std::size_t(component_size(component_type));
  std::memset(dst, 0, count * stride);
  for (std::size_t i = 0; i < count; ++i)
    for (int col = 0; col < c.columns; ++col)
      std::memcpy(dst + i * stride + std::size_t(col) * c.column_stride,
                  src + i * packed + std::size_t(col) * column_bytes, column_bytes);
}

}  // namespace curvify::io
