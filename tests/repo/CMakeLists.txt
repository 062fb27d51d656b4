# The repository itself: the curated test data keeps its rules (licences, size, every file
# used, the features it must cover) and every link in README.md and docs/ resolves inside the
# repository.
find_package(nlohmann_json REQUIRED)
curvify_add_test(NAME curvify_repo_tests
  SOURCES test_data_test.cpp doc_links_test.cpp
  LIBS curvify::io nlohmann_json::nlohmann_json)
target_include_directories(curvify_repo_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)

# The developer guide's size rules (scripts/sizes.py): source files at most 600 lines,
# functions at most 120 unless a "Long by design" comment says why.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME repo_source_sizes COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/sizes.py)
