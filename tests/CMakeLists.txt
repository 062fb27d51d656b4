find_package(GTest REQUIRED)
include(GoogleTest)

# Third-party models: the curated set in the repository (tests/data/README.md). Every test
# finds its data there or builds it; nothing outside the repository is needed.
set(CURVIFY_TEST_DATA "${PROJECT_SOURCE_DIR}/tests/data")
# A larger folder of the same layout, where it exists beside the checkout, adds coverage:
# the asset tests run once more over it (label `shared_assets`, curvify_add_shared_assets_test).
# Without it those runs are not registered at all, so a bare clone has no skipped test for them.
# Not in the sanitizer build: there the curated set is the coverage (the conversion
# invariants over ../shared/assets alone took 15 min under ASan on the CI machine, about as
# long as the rest of that suite).
get_filename_component(CURVIFY_SHARED_ASSETS "${PROJECT_SOURCE_DIR}/../shared/assets" ABSOLUTE)
if(IS_DIRECTORY "${CURVIFY_SHARED_ASSETS}/glTF-Sample-Assets" AND NOT CURVIFY_SANITIZE)
  set(CURVIFY_HAVE_SHARED_ASSETS ON)
  message(STATUS "curvify: ${CURVIFY_SHARED_ASSETS} found: tests labelled shared_assets run over it too")
else()
  set(CURVIFY_HAVE_SHARED_ASSETS OFF)
endif()

# curvify_add_shared_assets_test(NAME name COMMAND ... [TIMEOUT s]): a test run with
# CURVIFY_ASSETS pointing at ../shared/assets, labelled shared_assets; nothing without it.
function(curvify_add_shared_assets_test)
  cmake_parse_arguments(S "" "NAME;TIMEOUT" "COMMAND" ${ARGN})
  if(NOT CURVIFY_HAVE_SHARED_ASSETS)
    return()
  endif()
  add_test(NAME ${S_NAME} COMMAND ${S_COMMAND})
  if(NOT S_TIMEOUT)
    set(S_TIMEOUT 1500)
  endif()
  set_tests_properties(${S_NAME} PROPERTIES LABELS shared_assets TIMEOUT ${S_TIMEOUT}
                       ENVIRONMENT "CURVIFY_ASSETS=${CURVIFY_SHARED_ASSETS}")
endfunction()

# curvify_test_paths(target [NAME tool-target ...]): the source tree and the test data, and
# for each NAME=tool pair the tool's executable, as compile definitions relative to the
# target's folder (CURVIFY_SOURCE_DIR_REL, CURVIFY_TEST_DATA_REL, <NAME>_REL), which
# tests/test_paths.h turns into absolute paths at run time: no absolute path in a test's
# compile command, so every clone of the same layout compiles its tests from the cache.
function(curvify_test_paths target)
  file(RELATIVE_PATH source_rel "${CMAKE_CURRENT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
  target_compile_definitions(${target} PRIVATE CURVIFY_SOURCE_DIR_REL="${source_rel}"
                             CURVIFY_TEST_DATA_REL="${source_rel}/tests/data")
  foreach(pair ${ARGN})
    string(REPLACE "=" ";" parts "${pair}")
    list(GET parts 0 name)
    list(GET parts 1 tool)
    target_compile_definitions(${target} PRIVATE
      ${name}_REL="$<PATH:RELATIVE_PATH,$<TARGET_FILE:${tool}>,${CMAKE_CURRENT_BINARY_DIR}>")
    add_dependencies(${target} ${tool})
  endforeach()
endfunction()

# curvify_add_test(NAME name SOURCES ... LIBS ... [ENVIRONMENT VAR=value ...]): one GoogleTest
# binary per module; ENVIRONMENT is set for each of its tests.
function(curvify_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;ENVIRONMENT" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main curvify_warnings)
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  curvify_test_paths(${T_NAME})
  if(T_ENVIRONMENT)
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${T_ENVIRONMENT}")
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# One folder per lib/ module or tool; each adds its own test binaries. Every folder is required:
# a missing one is a configure error, not a silently smaller suite.
foreach(dir kernel scene io convert inspect render tools samples package reliability repo web)
  add_subdirectory(${dir})
endforeach()
