cmake_minimum_required(VERSION 3.25)
project(curvify VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Puts Euclidean 3D scenes into elliptic, spherical and hyperbolic space")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CURVIFY_BUILD_TESTS "Build the test suite" ON)
option(CURVIFY_BUILD_BENCH "Build the benchmarks" ON)
option(CURVIFY_BUILD_VIEWER "Build curvify-view (OpenGL, OpenImageIO)" ON)
option(CURVIFY_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CURVIFY_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; implies CURVIFY_SANITIZE)" OFF)

# Warnings for our own targets only; third-party headers are included as SYSTEM.
add_library(curvify_warnings INTERFACE)
target_compile_options(curvify_warnings INTERFACE -Wall -Wextra)

# The fuzzers need every library compiled with libFuzzer's coverage instrumentation; the same
# build then also runs the test suite under the sanitizers (scripts/test.sh --sanitize).
if(CURVIFY_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CURVIFY_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(CURVIFY_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(CURVIFY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The modules name their install-tree include folder (CMAKE_INSTALL_INCLUDEDIR) themselves.
include(GNUInstallDirs)
add_subdirectory(lib)
add_subdirectory(tools)

if(CURVIFY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CURVIFY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CURVIFY_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)
