# The curvify tool: exit codes, batches past bad files, the report, shards, never overwriting.
find_package(nlohmann_json REQUIRED)
curvify_add_test(NAME curvify_cli_tests
  SOURCES curvify_cli_test.cpp
  LIBS curvify_convert_checks curvify_io nlohmann_json::nlohmann_json)
curvify_test_paths(curvify_cli_tests CURVIFY_TOOL=curvify)
add_dependencies(curvify_cli_tests curvify)

# ConvertOptions::max_memory (the converter's side of --max-memory).
curvify_add_test(NAME curvify_memory_budget_tests
  SOURCES memory_budget_test.cpp
  LIBS curvify_convert_checks)

set(man_tools)
foreach(tool curvify curvify-view curvify-inspect curvify-samples)
  if(TARGET ${tool})
    list(APPEND man_tools $<TARGET_FILE:${tool}>)
  endif()
endforeach()

# The jq lines of docs/pipelines.md on real reports.
add_test(NAME pipelines_doc COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipelines_doc_test.sh
         $<TARGET_FILE:curvify> ${PROJECT_SOURCE_DIR})
set_tests_properties(pipelines_doc PROPERTIES SKIP_RETURN_CODE 77)

# docs/jobs/slurm-array.sh as a job array on a single-node Slurm the test starts and stops;
# skipped without slurm-wlm and munge (scripts/setup.sh) or without root.
add_test(NAME slurm_array COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh
         $<TARGET_FILE:curvify> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# One exit-code scheme for all the tools (docs/exit-codes.md).
add_test(NAME exit_codes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes_test.sh ${man_tools})

# Man pages (cmake/man.cmake, where help2man is installed) name every option of --help.
if(TARGET curvify_man_pages AND CURVIFY_HELP2MAN)
  add_test(NAME man_pages
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_pages_test.sh ${PROJECT_BINARY_DIR}/man ${man_tools})
endif()

# curvify --draco: compressed output passes curvify-inspect (docs/io.md, "Draco output").
curvify_add_test(NAME curvify_draco_output_tests
  SOURCES draco_output_test.cpp
  LIBS curvify_inspect curvify_io nlohmann_json::nlohmann_json)
curvify_test_paths(curvify_draco_output_tests CURVIFY_TOOL=curvify)
if(CURVIFY_SANITIZE)
  target_compile_definitions(curvify_draco_output_tests PRIVATE CURVIFY_TEST_SANITIZED=1)
endif()
add_dependencies(curvify_draco_output_tests curvify)

# curvify --meshopt: lossless EXT_meshopt_compression output, read back and inspected (docs/io.md).
curvify_add_test(NAME curvify_meshopt_output_tests
  SOURCES meshopt_output_test.cpp
  LIBS curvify_inspect curvify_io nlohmann_json::nlohmann_json)
curvify_test_paths(curvify_meshopt_output_tests CURVIFY_TOOL=curvify)
target_include_directories(curvify_meshopt_output_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
add_dependencies(curvify_meshopt_output_tests curvify)
