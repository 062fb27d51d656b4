// Every model of the test data (tests/data, or $CURVIFY_ASSETS: test_data.h) converted in each
// geometry and both placements, each output
// checked against docs/format.md (the placement rule on every vertex, the manifold and tangent
// invariants, node isometries, the tolerance on every triangle, closed meshes staying closed),
// plus byte-identical output on a second run and the Khronos validator over the results.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "convert_checks.h"
#include "curvify/io.h"
#include "test_data.h"

namespace curvify::test {
namespace {

namespace fs = std::filesystem;

const fs::path kAssets = test_data::root();

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// One file per glTF sample model (the first of glTF-Binary, glTF, glTF-Embedded, glTF-Draco,
// glTF-Quantized that exists), every other glTF variant separately, and every OBJ.
struct AssetList {
  std::vector<fs::path> main, variants;
};

AssetList find_assets() {
  AssetList list;
  const fs::path models = kAssets / "glTF-Sample-Assets" / "Models";
  if (fs::is_directory(models)) {
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(models))
      if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& dir : dirs) {
      bool have_main = false;
      for (const char* variant :
           {"glTF-Binary", "glTF", "glTF-Embedded", "glTF-Draco", "glTF-Quantized"}) {
        if (!fs::is_directory(dir / variant)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(dir / variant)) {
          const std::string ext = lower(e.path().extension().string());
          if (ext == ".gltf" || ext == ".glb") files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        for (const fs::path& f : files) (have_main ? list.variants : list.main).push_back(f);
        if (!files.empty()) have_main = true;
      }
    }
  }
  const fs::path obj = kAssets / "obj";
  if (fs::is_directory(obj)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(obj))
      if (e.is_regular_file() && lower(e.path().extension().string()) == ".obj")
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    list.main.insert(list.main.end(), files.begin(), files.end());
  }
  return list;
}

const AssetList& assets() {
  static const AssetList list = find_assets();
  return list;
}

fs::path output_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("curvify-convert-assets-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string short_name(const fs::path& file) {
  return file.lexically_relative(kAssets).string();
}

std::vector<std::size_t> boundaries(const Scene& s) {
  std::vector<std::size_t> b;
  for (std::size_t m = 0; m < s.document.meshes.size(); ++m) b.push_back(boundary_edges(s, int(m)));
  return b;
}

struct Config {
  Geometry geometry;
  Placement placement;
  Refine refine = Refine::adaptive;
};

void convert_and_check(const fs::path& file, const Config& config) {
  SCOPED_TRACE(short_name(file) + " " + std::string(geometry_name(config.geometry)) + " " +
               std::string(placement_name(config.placement)) + " " +
               std::string(refine_name(config.refine)));
  Scene scene = read_scene(file);
  const std::vector<std::size_t> before = boundaries(scene);
  ConvertOptions o;
  o.geometry = config.geometry;
  o.placement = config.placement;
  o.refine = config.refine;
  const ConvertReport r = convert_scene(scene, o);
  EXPECT_GE(r.triangles_out, r.triangles_in);
  const CheckResult c = check_converted(scene, r.tolerance);
  for (const auto& f : c.failures) ADD_FAILURE() << f;
  if (r.max_deviation && c.triangles > 0) {
    EXPECT_LE(*r.max_deviation, r.tolerance * (1 + 1e-9));
  }
  const std::vector<std::size_t> after = boundaries(scene);
  for (std::size_t m = 0; m < before.size(); ++m)
    if (before[m] == 0) {
      EXPECT_EQ(after[m], 0u) << "meshes[" << m << "] was closed";
    }
}

class ConvertAssets : public ::testing::TestWithParam<Config> {};

TEST_P(ConvertAssets, EveryModelMeetsTheFormat) {
  ASSERT_FALSE(assets().main.empty()) << "no models under " << kAssets;
  const Config config = GetParam();
  for (const fs::path& file : assets().main) {
    try {
      convert_and_check(file, config);
    } catch (const std::exception& e) {
      ADD_FAILURE() << short_name(file) << ": " << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllGeometries, ConvertAssets,
    ::testing::Values(Config{Geometry::hyperbolic, Placement::object},
                      Config{Geometry::hyperbolic, Placement::world},
                      Config{Geometry::elliptic, Placement::object},
                      Config{Geometry::elliptic, Placement::world},
                      Config{Geometry::spherical, Placement::object},
                      Config{Geometry::spherical, Placement::world},
                      Config{Geometry::euclidean, Placement::object},
                      Config{Geometry::euclidean, Placement::world},
                      Config{Geometry::hyperbolic, Placement::object, Refine::compact},
                      Config{Geometry::elliptic, Placement::world, Refine::compact}),
    [](const auto& info) {
      const std::string mode = info.param.refine == Refine::adaptive
                                   ? ""
                                   : "_" + std::string(refine_name(info.param.refine));
      return std::string(geometry_name(info.param.geometry)) + "_" +
             std::string(placement_name(info.param.placement)) + mode;
    });

TEST(ConvertAssetsVariants, EveryVariantConverts) {
  ASSERT_FALSE(assets().variants.empty()) << "no model variants under " << kAssets;
  for (const fs::path& file : assets().variants) {
    try {
      convert_and_check(file, {Geometry::hyperbolic, Placement::object});
    } catch (const std::exception& e) {
      ADD_FAILURE() << short_name(file) << ": " << e.what();
    }
  }
}

std::vector<std::uint8_t> bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ConvertAssetsDeterminism, SecondRunIsByteIdentical) {
  ASSERT_FALSE(assets().main.empty()) << "no models under " << kAssets;
  const fs::path dir = output_dir() / "determinism";
  fs::create_directories(dir);
  std::size_t index = 0;
  for (const fs::path& file : assets().main) {
    SCOPED_TRACE(short_name(file));
    const std::size_t i = index++;
    const Placement placement = i % 2 ? Placement::world : Placement::object;
    const Refine refine = i % 4 >= 2 ? Refine::compact : Refine::adaptive;
    std::vector<std::uint8_t> runs[2];
    for (int run = 0; run < 2; ++run) {
      Scene scene = read_scene(file);
      ConvertOptions o;
      o.placement = placement;
      o.refine = refine;
      convert_scene(scene, o);
      const fs::path out = dir / ("run" + std::to_string(run) + ".glb");
      write_scene(scene, out);
      runs[run] = bytes_of(out);
    }
    EXPECT_FALSE(runs[0].empty());
    EXPECT_TRUE(runs[0] == runs[1]);
  }
}

// Runs scripts/validate.sh over a folder; returns its exit code and output.
std::pair<int, std::string> validate_folder(const fs::path& dir, const std::string& name) {
  const fs::path script = fs::path(CURVIFY_SOURCE_DIR) / "scripts" / "validate.sh";
  const fs::path log = output_dir() / (name + ".log");
  const std::string command =
      "bash '" + script.string() + "' '" + dir.string() + "' > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1,
          std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()}};
}

// The scenes built in convert_checks.cpp with the structures of real files (several primitives a
// mesh sharing seams, nested rotated nodes, instancing, animation, 8 morph targets), converted
// into each curved geometry and both placements, written, read back, and validated.
TEST(ConvertStructuresValidator, WrittenFilesReadBackAndValidate) {
  const fs::path dir = output_dir() / "structures";
  fs::create_directories(dir);
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical})
    for (const Placement placement : {Placement::object, Placement::world})
      for (int which = 0; which < 2; ++which) {
        Scene scene = which == 0 ? vehicle_scene() : morphing_scene();
        ConvertOptions o;
        o.geometry = g;
        o.placement = placement;
        const ConvertReport report = convert_scene(scene, o);
        const fs::path file =
            dir / (std::string(which ? "morph_" : "vehicle_") + std::string(geometry_name(g)) +
                   "_" + std::string(placement_name(placement)) + ".glb");
        write_scene(scene, file);
        const Scene back = read_scene(file);
        const CheckResult c = check_converted(back, report.tolerance);
        for (const auto& f : c.failures) ADD_FAILURE() << file.filename() << ": " << f;
        EXPECT_EQ(back.document.meshes.size(), scene.document.meshes.size());
      }
  const auto [code, text] = validate_folder(dir, "structures");
  if (code == 77) GTEST_SKIP() << "validator unavailable: " << text;
  EXPECT_EQ(code, 0) << text;
  EXPECT_NE(text.find(" 0 errors"), std::string::npos) << text;
}

TEST(ConvertAssetsValidator, ZeroValidatorErrors) {
  ASSERT_FALSE(assets().main.empty()) << "no models under " << kAssets;
  const fs::path script = fs::path(CURVIFY_SOURCE_DIR) / "scripts" / "validate.sh";
  ASSERT_TRUE(fs::exists(script)) << script;
  const fs::path dir = output_dir() / "validator";
  fs::create_directories(dir);
  std::size_t written = 0;
  for (const fs::path& file : assets().main) {
    for (const Config config : {Config{Geometry::hyperbolic, Placement::object},
                                Config{Geometry::elliptic, Placement::world},
                                Config{Geometry::hyperbolic, Placement::world, Refine::compact}}) {
      try {
        Scene scene = read_scene(file);
        ConvertOptions o;
        o.geometry = config.geometry;
        o.placement = config.placement;
        o.refine = config.refine;
        convert_scene(scene, o);
        write_scene(scene, dir / (std::string(geometry_name(config.geometry)) + "_" +
                                  std::to_string(written) + "_" + file.stem().string() + ".glb"));
        ++written;
      } catch (const std::exception& e) {
        ADD_FAILURE() << short_name(file) << ": " << e.what();
      }
    }
  }
  const fs::path log = output_dir() / "validator.log";
  const std::string command =
      "bash '" + script.string() + "' '" + dir.string() + "' > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (code == 77) GTEST_SKIP() << "validator unavailable: " << text;
  EXPECT_EQ(code, 0) << text;
  EXPECT_NE(text.find(" 0 errors"), std::string::npos) << text;
}

}  // namespace
}  // namespace curvify::test
