// EXT_meshopt_compression on files gltfpack made from the bundled data (make_meshopt_inputs.sh,
// the fixture of these tests; its folder is $CURVIFY_MESHOPT_INPUTS). The codecs are lossless:
// -c, -cf and -c with finer quantization decode to exactly what gltfpack writes without -c
// (the index codec may rotate a triangle's vertices, keeping its winding). And a conversion of
// any of them, -cc's filters included, equals the conversion of the bundled source within the
// quantization error. Skipped when the fixture could not run (no node/npm, offline); the
// reader's rules are tested without gltfpack in tests/reliability/hostile_meshopt_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "curvify/convert.h"
#include "curvify/io.h"
#include "gltf_test_support.h"

namespace curvify {
namespace {

namespace fs = std::filesystem;
using gltf_test::expect_same_data;

struct P4 {
  double x, y, z, w;
};

fs::path inputs() {
  const char* dir = std::getenv("CURVIFY_MESHOPT_INPUTS");
  return dir ? fs::path(dir) : fs::path();
}

std::vector<std::string> models() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(inputs())) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

class MeshoptInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    if (inputs().empty() || !fs::is_directory(inputs()))
      GTEST_SKIP() << "CURVIFY_MESHOPT_INPUTS is not a folder (make_meshopt_inputs.sh skipped)";
  }
};

TEST_F(MeshoptInputs, LosslessModesDecodeToTheUncompressedData) {
  for (const std::string& m : models()) {
    expect_same_data(inputs() / m / "c.glb", inputs() / m / "q.glb");
    expect_same_data(inputs() / m / "cf.glb", inputs() / m / "q.glb");
    expect_same_data(inputs() / m / "c16.glb", inputs() / m / "q16.glb");
  }
}

// Every _POSITION4D point of a conversion (world placement, no refinement, radius R).
std::vector<P4> converted_points(Scene scene, double radius, ConvertReport* report = nullptr) {
  ConvertOptions o;
  o.geometry = Geometry::hyperbolic;
  o.placement = Placement::world;
  o.refine = Refine::none;
  if (radius > 0) o.radius = radius;
  const ConvertReport r = convert_scene(scene, o);
  if (report) *report = r;
  std::vector<P4> points;
  for (const auto& mesh : scene.document.meshes)
    for (const auto& p : mesh.primitives) {
      auto it = p.attributes.find("_POSITION4D");
      if (it == p.attributes.end()) continue;
      const AccessorData& d = scene.data[std::size_t(it->second)];
      for (std::size_t k = 0; k < d.count; ++k) {
        float v[4];
        std::memcpy(v, d.bytes.data() + 16 * k, 16);
        points.push_back({v[0], v[1], v[2], v[3]});
      }
    }
  return points;
}

// The largest distance from a point of `a` to the nearest point of `b` (4D Euclidean).
double farthest_from(const std::vector<P4>& a, std::vector<P4> b) {
  auto key = [](const P4& p) { return p.x; };
  std::sort(b.begin(), b.end(), [&](const P4& p, const P4& q) { return key(p) < key(q); });
  double worst = 0;
  for (const P4& p : a) {
    double best = std::numeric_limits<double>::infinity();
    auto start = std::lower_bound(b.begin(), b.end(), key(p),
                                  [&](const P4& q, double x) { return key(q) < x; });
    for (auto it = start; it != b.end() && key(*it) - key(p) < best; ++it)
      best = std::min(best, std::sqrt(std::pow(it->x - p.x, 2) + std::pow(it->y - p.y, 2) +
                                      std::pow(it->z - p.z, 2) + std::pow(it->w - p.w, 2)));
    for (auto it = start; it != b.begin() && key(p) - key(*(it - 1)) < best;) {
      --it;
      best = std::min(best, std::sqrt(std::pow(it->x - p.x, 2) + std::pow(it->y - p.y, 2) +
                                      std::pow(it->z - p.z, 2) + std::pow(it->w - p.w, 2)));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

Scene read_source(const fs::path& dir) {
  if (fs::exists(dir / "source.glb")) return read_scene(dir / "source.glb");
  std::ifstream in(dir / "source.path");
  std::string path;
  std::getline(in, path);
  return read_scene(path);
}

TEST_F(MeshoptInputs, ConversionsEqualTheSourcesWithinTheQuantizationError) {
  for (const std::string& m : models()) {
    SCOPED_TRACE(m);
    const Scene source = read_source(inputs() / m);
    ConvertReport report;
    const std::vector<P4> expected = converted_points(source, 0, &report);
    // gltfpack quantizes positions on a grid over the bounds (-vp bits; the bounds span at
    // most 2R on each axis, as --fit puts the farthest vertex at distance R): at most half a
    // step on each axis, which the exponential map stretches by at most sqrt(cosh 2) within
    // curved distance 1 (the hyperboloid's 4D Euclidean metric), in 4D units of R.
    const double extent = 2 * report.radius;
    for (const auto& [variant, bits] :
         std::vector<std::pair<std::string, int>>{{"c", 14}, {"cc", 14}, {"c16", 16}}) {
      SCOPED_TRACE(variant);
      const std::vector<P4> got =
          converted_points(read_scene(inputs() / m / (variant + ".glb")), report.radius);
      ASSERT_FALSE(got.empty());
      const double step = extent / ((1 << bits) - 1);
      const double bound = std::sqrt(3.0) * step / 2 * std::sqrt(std::cosh(2.0)) / report.radius;
      const double there = farthest_from(got, expected), back = farthest_from(expected, got);
      EXPECT_LE(there, bound) << "a compressed vertex far from every source vertex";
      EXPECT_LE(back, bound) << "a source vertex far from every compressed vertex";
      std::printf("%s %s: %zu points, farthest %.3g and %.3g, bound %.3g\n", m.c_str(),
                  variant.c_str(), got.size(), there, back, bound);
    }
  }
}

TEST_F(MeshoptInputs, KhrMeshoptWithTheVersion1CodecIsRefusedInOneLine) {
  for (const std::string& m : models()) {
    const fs::path file = inputs() / m / "khr.glb";
    try {
      read_scene(file);
      ADD_FAILURE() << file << " read: libmeshoptimizer 0.18 cannot decode the version 1 codec";
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(file.string() + ": bufferViews[", 0), 0u) << message;
      EXPECT_NE(message.find("KHR_meshopt_compression: vertex codec version 1"), std::string::npos)
          << message;
    }
  }
}

}  // namespace
}  // namespace curvify
