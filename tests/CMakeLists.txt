find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that read ../shared/assets find it here; they skip with a message when it is absent.
get_filename_component(CURVIFY_SHARED_ASSETS "${PROJECT_SOURCE_DIR}/../shared/assets" ABSOLUTE)

# curvify_add_test(NAME name SOURCES ... LIBS ... [ENVIRONMENT VAR=value ...]): one GoogleTest
# binary per module; ENVIRONMENT is set for each of its tests.
function(curvify_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;ENVIRONMENT" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main curvify_warnings)
  target_compile_definitions(${T_NAME} PRIVATE
    CURVIFY_SHARED_ASSETS="${CURVIFY_SHARED_ASSETS}"
    CURVIFY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_ENVIRONMENT)
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${T_ENVIRONMENT}")
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# One folder per lib/ module or tool; each adds its own test binaries.
foreach(dir kernel scene io convert inspect render tools samples package reliability web)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
