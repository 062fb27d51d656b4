// Helpers that scene.cpp (accessor data) and scene_checks.cpp (the consistency checks) share.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace curvify::scene_detail {

// A little-endian value of type T at p (glTF buffers; any alignment).
template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// "meshes[3]", for messages.
inline std::string index_name(std::string_view kind, std::size_t i) {
  return std::string(kind) + "[" + std::to_string(i) + "]";
}

}  // namespace curvify::scene_detail
