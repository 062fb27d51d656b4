find_package(nlohmann_json REQUIRED)
# The glTF reader's and writer's tests, and the OBJ reader's (obj_tests.cmake). Fixtures are
# written by the tests into temporary folders; the sample models are read in place from
# tests/data (test_data.h).
curvify_add_test(NAME curvify_gltf_tests
  SOURCES gltf_roundtrip_test.cpp gltf_malformed_test.cpp gltf_writer_test.cpp gltf_reader_test.cpp
  LIBS curvify::io nlohmann_json::nlohmann_json)
target_include_directories(curvify_gltf_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/io/src)

# The Khronos validator over what we write: a small tool writes every sample model as .glb,
# .gltf and Draco .glb, then scripts/validate.sh checks them (skipped without node/npm, and
# skipped, not failed, when the fixture that writes them was skipped: run_if_present.sh).
add_executable(curvify_write_samples write_samples.cpp)
target_link_libraries(curvify_write_samples PRIVATE curvify::io curvify_warnings)
set(CURVIFY_VALIDATOR_OUT "${CMAKE_CURRENT_BINARY_DIR}/validator-out")
add_test(NAME curvify_write_samples
         COMMAND curvify_write_samples "${CURVIFY_TEST_DATA}/glTF-Sample-Assets" "${CURVIFY_VALIDATOR_OUT}")
set_tests_properties(curvify_write_samples PROPERTIES FIXTURES_SETUP gltf_samples)
add_test(NAME curvify_validate_samples
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_if_present.sh" "${CURVIFY_VALIDATOR_OUT}"
                 bash "${PROJECT_SOURCE_DIR}/scripts/validate.sh" "${CURVIFY_VALIDATOR_OUT}")
set_tests_properties(curvify_validate_samples PROPERTIES FIXTURES_REQUIRED gltf_samples
                     SKIP_RETURN_CODE 77 TIMEOUT 900)

# The same over ../shared/assets where it exists (label shared_assets).
if(CURVIFY_HAVE_SHARED_ASSETS)
  set(shared_out "${CMAKE_CURRENT_BINARY_DIR}/validator-out-shared")
  curvify_add_shared_assets_test(NAME shared_assets_write_samples
    COMMAND curvify_write_samples "${CURVIFY_SHARED_ASSETS}/glTF-Sample-Assets" "${shared_out}")
  set_tests_properties(shared_assets_write_samples PROPERTIES FIXTURES_SETUP gltf_shared_samples)
  curvify_add_shared_assets_test(NAME shared_assets_validate_samples
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_if_present.sh" "${shared_out}"
            bash "${PROJECT_SOURCE_DIR}/scripts/validate.sh" "${shared_out}")
  set_tests_properties(shared_assets_validate_samples PROPERTIES FIXTURES_REQUIRED gltf_shared_samples
                       SKIP_RETURN_CODE 77)
  # The glTF round trips and the OBJ models over the larger set.
  curvify_add_shared_assets_test(NAME shared_assets_gltf_round_trips
    COMMAND curvify_gltf_tests --gtest_filter=SampleAssets.*:Khronos/SampleRoundTrip.*)
  curvify_add_shared_assets_test(NAME shared_assets_obj_models
    COMMAND curvify_obj_tests --gtest_filter=ObjAssets.*)
endif()

include(obj_tests.cmake)

# EXT_meshopt_compression on what gltfpack makes of the bundled data: the fixture makes the
# files (tests/io/make_meshopt_inputs.sh; 77 = skipped without node/npm or offline), then the
# tests read and convert them.
add_executable(curvify_meshopt_tests meshopt_inputs_test.cpp)
target_link_libraries(curvify_meshopt_tests PRIVATE curvify::io curvify::convert GTest::gtest_main
                      curvify_warnings)
target_include_directories(curvify_meshopt_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
curvify_test_paths(curvify_meshopt_tests)
set(CURVIFY_MESHOPT_INPUTS "${CMAKE_CURRENT_BINARY_DIR}/meshopt-inputs")
add_test(NAME curvify_make_meshopt_inputs
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/make_meshopt_inputs.sh" "${CURVIFY_MESHOPT_INPUTS}")
set_tests_properties(curvify_make_meshopt_inputs PROPERTIES FIXTURES_SETUP meshopt_inputs
                     SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME curvify_meshopt_inputs
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_if_present.sh" "${CURVIFY_MESHOPT_INPUTS}"
                 $<TARGET_FILE:curvify_meshopt_tests>)
set_tests_properties(curvify_meshopt_inputs PROPERTIES FIXTURES_REQUIRED meshopt_inputs
                     SKIP_RETURN_CODE 77 ENVIRONMENT "CURVIFY_MESHOPT_INPUTS=${CURVIFY_MESHOPT_INPUTS}")
