// Helpers for the reliability tests: a temporary folder, files written byte for byte, the
// one-line-error contract, and a small valid glTF to break.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gltf_test_support.h"

#include <nlohmann/json.hpp>

#include "curvify/io.h"

namespace curvify::reliability {

namespace fs = std::filesystem;
using nlohmann::json;

// The glTF tests' own: a temporary folder, files byte for byte, little-endian appends, base64.
using gltf_test::append;
using gltf_test::data_uri;
using gltf_test::read_bytes;
using gltf_test::TempDir;
using gltf_test::write_bytes;
using gltf_test::write_text;

inline std::vector<std::uint8_t> triangle_buffer(const float normal[3] = nullptr) {
  static const float up[3] = {0, 0, 1};
  if (normal == nullptr) normal = up;
  std::vector<std::uint8_t> b;
  append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});  // 0: positions, 36 bytes
  for (int k = 0; k < 3; ++k) append<float>(b, {normal[0], normal[1], normal[2]});  // 36: normals
  append<std::uint16_t>(b, {0, 1, 2, 0});  // 72: indices + padding
  return b;
}

// A valid one-triangle glTF, buffer in a data URI.
inline json triangle_gltf(const std::vector<std::uint8_t>& buffer = triangle_buffer()) {
  json j = json::parse(R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
      {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 72, "byteLength": 6}]
  })");
  j["buffers"] = json::array({{{"byteLength", buffer.size()}, {"uri", data_uri(buffer)}}});
  return j;
}

// The message of the Error that reading `file` throws; "" when it reads. Any other exception
// fails the test.
inline std::string read_error(const fs::path& file, const ReadOptions& options = {}) {
  try {
    read_scene(file, options);
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": an exception that is not curvify::Error: " << e.what();
    return "(not an Error)";
  }
  return "";
}

// Checks the contract of a refused file: one line that starts with the file's name.
#define EXPECT_ONE_LINE_ERROR(message, file)                                                       \
  do {                                                                                             \
    const std::string m_ = (message);                                                              \
    EXPECT_FALSE(m_.empty()) << (file) << " was read without an error";                            \
    EXPECT_EQ(m_.find('\n'), std::string::npos) << "not one line: " << m_;                         \
    EXPECT_EQ(m_.rfind(fs::path(file).string(), 0), 0u) << "does not start with the file: " << m_; \
  } while (0)

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

// The time bounds of these tests are hang guards (a quadratic walk or a blocked read takes
// minutes), not speed goals (those are benchmarks). ASan+UBSan run this code 2 to 4 times
// slower, so a sanitizer build allows 4 times as long: a hang still fails, a slow build does
// not.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr double kSanitizerSlowdown = 4;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr double kSanitizerSlowdown = 4;
#else
inline constexpr double kSanitizerSlowdown = 1;
#endif
#else
inline constexpr double kSanitizerSlowdown = 1;
#endif

// A hang guard of `seconds` (in an unsanitized build).
inline double hang_bound(double seconds) {
  return seconds * kSanitizerSlowdown;
}

class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace curvify::reliability
