find_package(nlohmann_json REQUIRED)
# glTF reading and writing (ours) and the OBJ reader's tests (obj_tests.cmake, the OBJ
# engineer's). Fixtures are written by the tests into temporary folders; the shared sample
# assets are read in place (tests skip with a message when they are absent).
curvify_add_test(NAME curvify_gltf_tests
  SOURCES gltf_roundtrip_test.cpp gltf_malformed_test.cpp gltf_writer_test.cpp gltf_reader_test.cpp
  LIBS curvify::io nlohmann_json::nlohmann_json)
target_include_directories(curvify_gltf_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/io/src)

# The Khronos validator over what we write: a small tool writes every sample asset as .glb,
# .gltf and Draco .glb, then scripts/validate.sh checks them (skipped without node/npm).
add_executable(curvify_write_samples write_samples.cpp)
target_link_libraries(curvify_write_samples PRIVATE curvify::io curvify_warnings)
set(CURVIFY_VALIDATOR_OUT "${CMAKE_CURRENT_BINARY_DIR}/validator-out")
add_test(NAME curvify_write_samples
         COMMAND curvify_write_samples "${CURVIFY_SHARED_ASSETS}/glTF-Sample-Assets" "${CURVIFY_VALIDATOR_OUT}")
set_tests_properties(curvify_write_samples PROPERTIES FIXTURES_SETUP gltf_samples SKIP_RETURN_CODE 77)
add_test(NAME curvify_validate_samples
         COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/validate.sh" "${CURVIFY_VALIDATOR_OUT}")
set_tests_properties(curvify_validate_samples PROPERTIES FIXTURES_REQUIRED gltf_samples
                     SKIP_RETURN_CODE 77 TIMEOUT 900)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/obj_tests.cmake")
  include(obj_tests.cmake)
endif()
