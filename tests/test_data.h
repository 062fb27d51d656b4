// Where the tests find third-party models: the repository's curated set in tests/data/
// (tests/data/README.md), laid out like ../shared/assets (glTF-Sample-Assets/Models/<Name>/
// <variant>/ and obj/...), so that the same tests can also run over a larger folder of that
// layout: CURVIFY_ASSETS=<folder> (tests/CMakeLists.txt registers those runs under the
// `shared_assets` label when ../shared/assets exists). The default never depends on anything
// outside the repository.
#pragma once

#include <cstdlib>
#include <filesystem>

#include "test_paths.h"

namespace curvify::test_data {

// The curated set in the repository (its path: tests/test_paths.h).
inline std::filesystem::path curated() {
  return CURVIFY_TEST_DATA;
}

// The root the asset tests iterate: $CURVIFY_ASSETS when set and not empty, else curated().
inline std::filesystem::path root() {
  const char* env = std::getenv("CURVIFY_ASSETS");
  return env != nullptr && *env != '\0' ? std::filesystem::path(env) : curated();
}

}  // namespace curvify::test_data
