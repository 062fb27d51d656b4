# An external project built against an installed curvify (tests/package/run.sh drives it).
cmake_minimum_required(VERSION 3.25)
project(curvify_consumer CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(curvify REQUIRED)

# The library API: load, convert, save.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE curvify::curvify)

# The build-rule function: one rule per asset.
curvify_convert(TARGET converted_assets SOURCES ${CONSUMER_ASSETS} GEOMETRY elliptic FIT 1.2
                OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/converted)
