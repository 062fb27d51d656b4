find_package(nlohmann_json REQUIRED)
curvify_add_test(NAME inspect_tests SOURCES inspect_test.cpp connectivity_test.cpp animated_test.cpp
                 LIBS curvify_inspect curvify_convert_checks curvify_io curvify_samples nlohmann_json::nlohmann_json)
curvify_test_paths(inspect_tests CURVIFY_INSPECT_BIN=curvify-inspect)
add_dependencies(inspect_tests curvify-inspect)

# The conformance sweep (conformance.sh): every model and variant of tests/data, the feature
# scenes and the walker sample, in hyperbolic, elliptic and spherical space, converted twice,
# inspected and validated. It runs in the normal and in the sanitizer build (scripts/test.sh --sanitize).
add_test(NAME conformance COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/conformance.sh ${PROJECT_BINARY_DIR})
set_tests_properties(conformance PROPERTIES TIMEOUT 1800)
# The same over ../shared/assets where it exists (label shared_assets).
curvify_add_shared_assets_test(NAME shared_assets_conformance
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/conformance.sh ${PROJECT_BINARY_DIR} ${CURVIFY_SHARED_ASSETS}
  TIMEOUT 2400)
