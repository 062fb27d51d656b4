# Reliability: hostile and broken inputs, resource limits, every fuzzing finding as a
# regression test (docs/reliability.md), and fault tests of the curvify command line.
find_package(nlohmann_json REQUIRED)
find_package(meshoptimizer REQUIRED)

# The fuzzers' harnesses are compiled in (CURVIFY_FUZZ_IN_TESTS): findings_test.cpp runs every
# committed input of inputs/<target>/ and fuzz/corpus/<target>/ through them, in every build.
set(fuzz_dir ${PROJECT_SOURCE_DIR}/fuzz)
curvify_add_test(NAME curvify_reliability_tests
  SOURCES
    hostile_gltf_test.cpp
    hostile_files_test.cpp
    draco_header_test.cpp
    hostile_meshopt_test.cpp
    hostile_obj_test.cpp
    hostile_convert_test.cpp
    findings_test.cpp
    ${fuzz_dir}/gltf_fuzzer.cpp ${fuzz_dir}/glb_fuzzer.cpp ${fuzz_dir}/obj_fuzzer.cpp
    ${fuzz_dir}/mtl_fuzzer.cpp ${fuzz_dir}/draco_fuzzer.cpp ${fuzz_dir}/meshopt_fuzzer.cpp
    ${fuzz_dir}/convert_fuzzer.cpp
  LIBS curvify::io curvify::convert curvify::inspect nlohmann_json::nlohmann_json
       meshoptimizer::meshoptimizer)
target_compile_definitions(curvify_reliability_tests PRIVATE CURVIFY_FUZZ_IN_TESTS)
target_include_directories(curvify_reliability_tests PRIVATE ${fuzz_dir} ${PROJECT_SOURCE_DIR}/lib/io/src
                                                     ${PROJECT_SOURCE_DIR}/tests/io)

# The checks the fault tests call (not tests of their own, so not registered with CTest).
add_executable(curvify_cli_checks cli_checks.cpp)
target_link_libraries(curvify_cli_checks PRIVATE curvify::io nlohmann_json::nlohmann_json GTest::gtest_main
                      curvify_warnings)
target_include_directories(curvify_cli_checks PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/io)
curvify_test_paths(curvify_cli_checks)

# The converter's command line under faults, one CTest test a case (cli_faults_test.sh): kill -9
# mid-write, a read-only output folder, a full disk (1 MiB tmpfs), missing inputs, batch
# reports, SIGINT, SIGTERM and SIGHUP during a batch (and a second one). Exit code 77 = skipped, with
# the reason.
if(TARGET curvify)
  foreach(case kill9 unwritable full_disk missing_input batch_report sigint sigterm sighup
               signal_twice)
    add_test(NAME curvify_cli_fault_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_faults_test.sh $<TARGET_FILE:curvify>
                     $<TARGET_FILE:curvify_cli_checks> ${case})
    set_tests_properties(curvify_cli_fault_${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                         RUN_SERIAL TRUE)
  endforeach()
endif()
