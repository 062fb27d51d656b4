// Helpers for the OBJ reader tests: fixture files in a temporary folder, loading with the
// warnings collected, and reading attribute data back out of a scene.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "curvify/io.h"

namespace curvify::test {

namespace fs = std::filesystem;

// A folder of fixture files, removed with everything in it when the test ends.
class TempFolder {
 public:
  TempFolder() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info != nullptr ? std::string(info->test_suite_name()) + "." + info->name()
                                       : std::string("obj");
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = fs::temp_directory_path() / "curvify-obj-tests" /
            (name + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const fs::path& path() const { return path_; }

  // Writes `contents` to `name` (which may contain folders) and returns its path.
  fs::path write(const std::string& name, const std::string& contents) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << contents;
    return file;
  }

 private:
  fs::path path_;
};

// A tiny but real PNG signature plus padding: the reader keeps image bytes as they are.
inline std::string fake_png(const std::string& tag) {
  return std::string("\x89PNG\r\n\x1a\n", 8) + "not really an image: " + tag;
}

struct Loaded {
  Scene scene;
  std::vector<std::string> warnings;
};

inline Loaded load(const fs::path& file, ReadOptions options = {}) {
  Loaded loaded;
  options.warn = [&loaded](const std::string& message) { loaded.warnings.push_back(message); };
  loaded.scene = read_obj(file, options);
  return loaded;
}

inline bool any_warning_contains(const Loaded& loaded, const std::string& text) {
  for (const std::string& w : loaded.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

inline std::string all_warnings(const Loaded& loaded) {
  std::string out;
  for (const std::string& w : loaded.warnings) out += w + "\n";
  return out;
}

// The message of the curvify::Error that reading `file` throws ("" when it does not throw).
inline std::string read_error(const fs::path& file, ReadOptions options = {}) {
  try {
    read_obj(file, options);
  } catch (const Error& error) {
    return error.what();
  }
  return {};
}

using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}

// The scene's one primitive (a test fails unless there is exactly one).
inline const tinygltf::Primitive& only_primitive(const Scene& scene) {
  EXPECT_EQ(scene.document.meshes.size(), 1u);
  EXPECT_EQ(scene.document.meshes.at(0).primitives.size(), 1u);
  return scene.document.meshes.at(0).primitives.at(0);
}

// Values of a primitive's attribute, element-major; empty when it has none.
inline std::vector<double> attribute(const Scene& scene, const tinygltf::Primitive& primitive,
                                     const std::string& name) {
  const auto it = primitive.attributes.find(name);
  if (it == primitive.attributes.end()) return {};
  return scene.accessor(it->second).to_doubles();
}

inline std::vector<std::uint32_t> indices(const Scene& scene,
                                          const tinygltf::Primitive& primitive) {
  return scene.accessor(primitive.indices).to_indices();
}

inline Vec3 position(const std::vector<double>& positions, std::uint32_t i) {
  return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]};
}

// Twice the vector area of each triangle, summed.
inline Vec3 vector_area_sum(const Scene& scene, const tinygltf::Primitive& primitive) {
  const std::vector<double> p = attribute(scene, primitive, "POSITION");
  const std::vector<std::uint32_t> idx = indices(scene, primitive);
  Vec3 sum{};
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const Vec3 a = position(p, idx[t]), b = position(p, idx[t + 1]), c = position(p, idx[t + 2]);
    const Vec3 n = cross(sub(b, a), sub(c, a));
    for (int k = 0; k < 3; ++k) sum[k] += n[k];
  }
  return sum;
}

// Sum of the triangles' (unsigned) areas.
inline double area_sum(const Scene& scene, const tinygltf::Primitive& primitive) {
  const std::vector<double> p = attribute(scene, primitive, "POSITION");
  const std::vector<std::uint32_t> idx = indices(scene, primitive);
  double sum = 0;
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const Vec3 a = position(p, idx[t]), b = position(p, idx[t + 1]), c = position(p, idx[t + 2]);
    sum += 0.5 * norm(cross(sub(b, a), sub(c, a)));
  }
  return sum;
}

// Newell's normal of a polygon: twice its vector area.
inline Vec3 newell(const std::vector<Vec3>& polygon) {
  Vec3 n{};
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& a = polygon[i];
    const Vec3& b = polygon[(i + 1) % polygon.size()];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

}  // namespace curvify::test
