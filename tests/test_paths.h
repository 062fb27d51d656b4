// Paths the tests need (the source tree, the test data, the tools), given to the compiler
// relative to the test binary's folder (CURVIFY_*_REL, set by tests/CMakeLists.txt) and made
// absolute here at run time. So the compile command of a test is the same in every checkout
// and build folder of the same layout: a second clone (the CI's bare-clone step) compiles its
// tests from the compiler cache instead of again.
#pragma once

#include <filesystem>
#include <string>

namespace curvify::test_paths {

// The folder of the running test binary.
inline const std::filesystem::path& binary_dir() {
  static const std::filesystem::path dir =
      std::filesystem::canonical("/proc/self/exe").parent_path();
  return dir;
}

// `relative` (to the test binary's folder) as an absolute path.
inline std::string from_binary(const char* relative) {
  return (binary_dir() / relative).lexically_normal().string();
}

}  // namespace curvify::test_paths

#ifdef CURVIFY_SOURCE_DIR_REL
#define CURVIFY_SOURCE_DIR ::curvify::test_paths::from_binary(CURVIFY_SOURCE_DIR_REL)
#endif
#ifdef CURVIFY_TEST_DATA_REL
#define CURVIFY_TEST_DATA ::curvify::test_paths::from_binary(CURVIFY_TEST_DATA_REL)
#endif
#ifdef CURVIFY_TOOL_REL
#define CURVIFY_TOOL ::curvify::test_paths::from_binary(CURVIFY_TOOL_REL)
#endif
#ifdef CURVIFY_INSPECT_BIN_REL
#define CURVIFY_INSPECT_BIN ::curvify::test_paths::from_binary(CURVIFY_INSPECT_BIN_REL)
#endif
#ifdef CURVIFY_VIEW_EXE_REL
#define CURVIFY_VIEW_EXE ::curvify::test_paths::from_binary(CURVIFY_VIEW_EXE_REL)
#endif
#ifdef CURVIFY_SAMPLES_TOOL_REL
#define CURVIFY_SAMPLES_TOOL ::curvify::test_paths::from_binary(CURVIFY_SAMPLES_TOOL_REL)
#endif
