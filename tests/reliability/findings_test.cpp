// Every fuzzing finding, and the fuzzers' committed seeds, run through the fuzzers' own
// harnesses (compiled in with CURVIFY_FUZZ_IN_TESTS): a read or conversion either works or
// stops with a one-line curvify::Error; a crash or a sanitizer report fails the test binary,
// a broken contract (another exception, a write that does not read back) fails the test.
// The inputs: tests/reliability/inputs/<target>/ (findings, named after what they found)
// and fuzz/corpus/<target>/ (small seeds). docs/reliability.md says how to add one.
#include <algorithm>

#include "fuzz_support.h"
#include "reliability_support.h"
#include "test_paths.h"

namespace curvify::fuzz {
int gltf_one(const std::uint8_t*, std::size_t);
int glb_one(const std::uint8_t*, std::size_t);
int obj_one(const std::uint8_t*, std::size_t);
int mtl_one(const std::uint8_t*, std::size_t);
int draco_one(const std::uint8_t*, std::size_t);
int meshopt_one(const std::uint8_t*, std::size_t);
int convert_one(const std::uint8_t*, std::size_t);
}  // namespace curvify::fuzz

namespace curvify::reliability {
namespace {

struct Target {
  const char* name;
  int (*run)(const std::uint8_t*, std::size_t);
};

const Target kTargets[] = {
    {"gltf", fuzz::gltf_one},       {"glb", fuzz::glb_one},     {"obj", fuzz::obj_one},
    {"mtl", fuzz::mtl_one},         {"draco", fuzz::draco_one}, {"meshopt", fuzz::meshopt_one},
    {"convert", fuzz::convert_one},
};

std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> files;
  for (const fs::path& dir : {fs::path(CURVIFY_SOURCE_DIR) / "tests/reliability/inputs" / target,
                              fs::path(CURVIFY_SOURCE_DIR) / "fuzz/corpus" / target}) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class Findings : public ::testing::TestWithParam<Target> {};

TEST_P(Findings, EveryCommittedInputKeepsTheContract) {
  const Target& t = GetParam();
  const auto files = inputs_of(t.name);
  if (files.empty()) GTEST_SKIP() << "no committed inputs for " << t.name;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const auto bytes = read_bytes(file);
    Stopwatch time;
    try {
      t.run(bytes.data(), bytes.size());
    } catch (const fuzz::Finding& f) {
      ADD_FAILURE() << file << ": " << f.what();
    }
    EXPECT_LT(time.seconds(), hang_bound(60)) << file;
  }
}

INSTANTIATE_TEST_SUITE_P(Fuzzers, Findings, ::testing::ValuesIn(kTargets),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace curvify::reliability
