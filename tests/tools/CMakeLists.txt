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
