find_package(nlohmann_json REQUIRED)
curvify_add_test(NAME inspect_tests SOURCES inspect_test.cpp connectivity_test.cpp
                 LIBS curvify_inspect curvify_convert_checks curvify_io curvify_samples nlohmann_json::nlohmann_json)
target_compile_definitions(inspect_tests PRIVATE CURVIFY_INSPECT_BIN="$<TARGET_FILE:curvify-inspect>")
add_dependencies(inspect_tests curvify-inspect)

# Every shared asset in every geometry and placement, inspected and validated.
add_test(NAME conformance
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/conformance.sh ${PROJECT_BINARY_DIR} ${CURVIFY_SHARED_ASSETS})
set_tests_properties(conformance PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)
