# The sample generator: a small library (reused by tests) and a thin tool.
add_library(curvify_samples STATIC scene_builder.cpp samples.cpp feature_scenes.cpp figures.cpp png.cpp)
target_include_directories(curvify_samples PUBLIC .)
target_link_libraries(curvify_samples PUBLIC curvify_scene PRIVATE curvify_warnings)

find_package(CLI11 REQUIRED)
add_executable(curvify-samples main.cpp)
target_link_libraries(curvify-samples PRIVATE curvify_samples curvify_io CLI11::CLI11 curvify_warnings)
