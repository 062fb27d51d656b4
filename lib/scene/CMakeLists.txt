find_package(nlohmann_json REQUIRED)
add_library(curvify_scene src/scene.cpp src/curved_space.cpp src/curved_pose.cpp
            src/fallback_pose.cpp src/json_value.cpp src/node_tree.cpp src/scene_checks.cpp)
add_library(curvify::scene ALIAS curvify_scene)
target_include_directories(curvify_scene PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(curvify_scene PUBLIC curvify_kernel curvify_tinygltf nlohmann_json::nlohmann_json PRIVATE curvify_warnings)
