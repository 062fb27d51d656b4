// Running the curvify tool from a test (CURVIFY_TOOL, test_paths.h) with its output in a log,
// reading a file whole, and a fixture with a temporary folder: shared by the compressed-output
// tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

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

}  // namespace curvify::tool_test
