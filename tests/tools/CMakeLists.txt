# The curvify tool: exit codes, batches past bad files, the report, shards, never overwriting.
find_package(nlohmann_json REQUIRED)
curvify_add_test(NAME curvify_cli_tests
  SOURCES curvify_cli_test.cpp
  LIBS curvify_convert_checks curvify_io nlohmann_json::nlohmann_json)
target_compile_definitions(curvify_cli_tests PRIVATE CURVIFY_TOOL="$<TARGET_FILE:curvify>")
add_dependencies(curvify_cli_tests curvify)

# ConvertOptions::max_memory (the converter's side of --max-memory).
curvify_add_test(NAME curvify_memory_budget_tests
  SOURCES memory_budget_test.cpp
  LIBS curvify_convert_checks)

# Man pages (cmake/man.cmake, where help2man is installed) name every option of --help.
if(TARGET curvify_man_pages AND CURVIFY_HELP2MAN)
  set(man_tools)
  foreach(tool curvify curvify-view curvify-inspect curvify-samples)
    if(TARGET ${tool})
      list(APPEND man_tools $<TARGET_FILE:${tool}>)
    endif()
  endforeach()
  add_test(NAME man_pages
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_pages_test.sh ${PROJECT_BINARY_DIR}/man ${man_tools})
endif()

# curvify --draco: compressed output passes curvify-inspect (docs/io.md, "Draco output").
curvify_add_test(NAME curvify_draco_output_tests
  SOURCES draco_output_test.cpp
  LIBS curvify_inspect curvify_io nlohmann_json::nlohmann_json)
target_compile_definitions(curvify_draco_output_tests PRIVATE CURVIFY_TOOL="$<TARGET_FILE:curvify>")
add_dependencies(curvify_draco_output_tests curvify)
