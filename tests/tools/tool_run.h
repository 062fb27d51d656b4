// Running the curvify tool from a test (CURVIFY_TOOL, test_paths.h) with its output in a log,
// reading a file whole, a fixture with a temporary folder, and the curated-data sweep: shared by
// the compressed-output tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "curvify/inspect.h"
#include "curvify/io.h"

#include "test_paths.h"

namespace curvify::tool_test {

// Runs `curvify ARGS > LOG 2>&1`; its exit code (-1 when it did not exit).
inline int run(const std::string& args, const std::filesystem::path& log) {
  const std::string command =
      "'" + std::string(CURVIFY_TOOL) + "' " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A fixture with a temporary folder of its own (removed after each test) and samples/.
class SampleOutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string suite = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = std::filesystem::temp_directory_path() /
           ("curvify-" + suite + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  const std::filesystem::path samples_ = std::filesystem::path(CURVIFY_SOURCE_DIR) / "samples";
};

// Geometry and placement pairs of convert_and_inspect_curated_data.
using Runs = std::vector<std::pair<const char*, const char*>>;
inline const Runs kBothPlacements = {{"hyperbolic", "object"}, {"hyperbolic", "world"},
                                     {"elliptic", "object"},   {"elliptic", "world"},
                                     {"spherical", "object"},  {"spherical", "world"}};
inline const Runs kOnePlacementEach = {
    {"hyperbolic", "object"}, {"elliptic", "world"}, {"spherical", "object"}};

// Converts the curated third-party models (tests/data: glTF sample assets of every variant, OBJ
// files) with `compression` (--draco or --meshopt) for each run: exit 0 means every file
// converted and its compressed output was read back and inspected by the tool itself (it
// removes and fails a file that does not pass); each output is then read and inspected here
// again, independently of the tool's own check.
inline void convert_and_inspect_curated_data(const std::string& compression, const Runs& runs,
                                             const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path data = CURVIFY_TEST_DATA;
  std::size_t models = 0;
  for (const auto& e : fs::recursive_directory_iterator(data)) {
    const std::string ext = e.path().extension().string();
    models += e.is_regular_file() && (ext == ".gltf" || ext == ".glb" || ext == ".obj");
  }
  ASSERT_GT(models, 20u) << "the curated test data is missing from " << data;
  for (const auto& [geometry, placement] : runs) {
    SCOPED_TRACE(std::string(geometry) + " " + placement);
    const fs::path out = dir / (std::string("data-") + geometry + "-" + placement);
    const fs::path report = out.string() + ".json";
    ASSERT_EQ(
        run("'" + data.string() + "' -o '" + out.string() + "' " + compression + " -q -j 2 -g " +
                geometry + " --placement " + placement + " --report '" + report.string() + "'",
            dir / "log.txt"),
        0)
        << text_of(dir / "log.txt");
    const auto j = nlohmann::json::parse(text_of(report));
    ASSERT_EQ(j["files"].size(), models);
    for (const auto& record : j["files"]) {
      ASSERT_EQ(record["status"], "ok") << record.dump();
      const std::string output = record["output"].get<std::string>();
      const InspectReport inspected = inspect_scene(read_scene(output));
      for (const InspectCheck& c : inspected.checks)
        EXPECT_TRUE(c.passed) << output << ": " << c.name << " " << c.max_error << " > " << c.limit
                              << " at " << c.worst;
    }
    fs::remove_all(out);
  }
}

}  // namespace curvify::tool_test
