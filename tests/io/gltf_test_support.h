// Helpers for the glTF tests: temporary folders, small files, the sample asset list, the
// JSON inside a written .gltf/.glb, and the error a read throws.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "curvify/io.h"
#include "test_data.h"

namespace curvify::gltf_test {

namespace fs = std::filesystem;
using nlohmann::json;

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("curvify-gltf-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

inline std::vector<std::uint8_t> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const fs::path& file, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

inline std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
         std::uint32_t(b[at + 3]) << 24;
}

// The JSON of a .gltf or of a .glb's JSON chunk.
inline json json_of(const fs::path& file) {
  const auto bytes = read_bytes(file);
  if (bytes.size() >= 20 && u32_at(bytes, 0) == 0x46546C67) {
    const std::uint32_t length = u32_at(bytes, 12);
    return json::parse(bytes.begin() + 20, bytes.begin() + 20 + length);
  }
  return json::parse(bytes.begin(), bytes.end());
}

// The message of the Error a read throws ("" when it does not throw).
inline std::string read_error(const fs::path& file, const ReadOptions& options = {}) {
  try {
    read_scene(file, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The Khronos sample models: tests/data's curated set, or $CURVIFY_ASSETS (test_data.h).
inline fs::path sample_assets() {
  return test_data::root() / "glTF-Sample-Assets";
}

// Every .gltf and .glb under the sample assets, sorted (none when the folder is absent).
inline std::vector<fs::path> sample_files() {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(sample_assets(), ec)) return files;
  for (const auto& e : fs::recursive_directory_iterator(sample_assets())) {
    const auto ext = e.path().extension();
    if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A base64 data URI of raw bytes.
inline std::string data_uri(const std::vector<std::uint8_t>& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out = "data:application/octet-stream;base64,";
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v =
        std::uint32_t(bytes[i]) << 16 | std::uint32_t(bytes[i + 1]) << 8 | bytes[i + 2];
    for (int k = 3; k >= 0; --k) out.push_back(t[(v >> (6 * k)) & 63]);
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(bytes[i]) << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(bytes[i]) << 16 | std::uint32_t(bytes[i + 1]) << 8;
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

template <typename T>
void append(std::vector<std::uint8_t>& out, std::initializer_list<T> values) {
  for (T v : values) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
}

// The two scenes hold the same accessor data, except that triangle-list indices may differ by
// a rotation of each triangle's vertices (meshopt's index codec rotates them, keeping the
// winding).
inline bool same_triangles(const std::vector<std::uint32_t>& a,
                           const std::vector<std::uint32_t>& b) {
  if (a.size() != b.size() || a.size() % 3 != 0) return false;
  for (std::size_t t = 0; t < a.size(); t += 3) {
    bool found = false;
    for (int r = 0; r < 3 && !found; ++r)
      found = a[t] == b[t + r] && a[t + 1] == b[t + (r + 1) % 3] && a[t + 2] == b[t + (r + 2) % 3];
    if (!found) return false;
  }
  return true;
}
inline void expect_same_data(const fs::path& compressed, const fs::path& plain) {
  SCOPED_TRACE(compressed.string() + " against " + plain.string());
  const Scene a = read_scene(compressed), b = read_scene(plain);
  ASSERT_EQ(a.data.size(), b.data.size());
  ASSERT_EQ(a.document.meshes.size(), b.document.meshes.size());
  std::vector<bool> triangles(a.data.size(), false);
  for (const auto& mesh : a.document.meshes)
    for (const auto& p : mesh.primitives)
      if (p.indices >= 0 && p.mode == TINYGLTF_MODE_TRIANGLES)
        triangles[std::size_t(p.indices)] = true;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    SCOPED_TRACE("accessors[" + std::to_string(i) + "]");
    EXPECT_EQ(a.data[i].count, b.data[i].count);
    EXPECT_EQ(a.data[i].type, b.data[i].type);
    EXPECT_EQ(a.data[i].component_type, b.data[i].component_type);
    if (triangles[i])
      EXPECT_TRUE(same_triangles(a.data[i].to_indices(), b.data[i].to_indices()));
    else
      EXPECT_TRUE(a.data[i].bytes == b.data[i].bytes);
  }
}

}  // namespace curvify::gltf_test
