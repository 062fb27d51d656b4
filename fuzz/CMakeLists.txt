# libFuzzer targets (CURVIFY_BUILD_FUZZERS, clang only). The whole build is compiled with
# -fsanitize=address,undefined,fuzzer-no-link (top-level CMakeLists.txt), so one build serves
# the sanitizer test suite and these fuzzers; only the fuzzers link libFuzzer's main.
# scripts/fuzz.sh builds and runs them; docs/reliability.md explains how.
find_package(nlohmann_json REQUIRED)

set(CURVIFY_FUZZERS gltf glb obj mtl draco meshopt convert)
foreach(name ${CURVIFY_FUZZERS})
  add_executable(curvify_fuzz_${name} ${name}_fuzzer.cpp)
  target_link_libraries(curvify_fuzz_${name} PRIVATE curvify::io nlohmann_json::nlohmann_json curvify_warnings)
  target_link_options(curvify_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  # The committed seeds and every past finding run once through the fuzzer as a test.
  set(dirs)
  foreach(dir ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${PROJECT_SOURCE_DIR}/tests/reliability/inputs/${name})
    if(IS_DIRECTORY ${dir})
      list(APPEND dirs ${dir})
    endif()
  endforeach()
  if(dirs)
    add_test(NAME curvify_fuzz_${name}_corpus
             COMMAND curvify_fuzz_${name} -runs=0 -rss_limit_mb=2048 -timeout=30 ${dirs})
  endif()
endforeach()
target_link_libraries(curvify_fuzz_convert PRIVATE curvify::convert)

# Builds the seed corpora at run time (scripts/fuzz.sh) from tests/data and the feature
# scenes of curvify-samples.
add_executable(curvify_fuzz_seeds make_seeds.cpp)
target_link_libraries(curvify_fuzz_seeds PRIVATE curvify_samples curvify::io nlohmann_json::nlohmann_json
                      curvify_warnings)

list(TRANSFORM CURVIFY_FUZZERS PREPEND curvify_fuzz_ OUTPUT_VARIABLE fuzz_targets)
add_custom_target(curvify_fuzzers DEPENDS curvify_fuzz_seeds ${fuzz_targets})
