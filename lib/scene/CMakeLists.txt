add_library(curvify_scene src/scene.cpp src/curved_space.cpp)
add_library(curvify::scene ALIAS curvify_scene)
target_include_directories(curvify_scene PUBLIC include)
target_link_libraries(curvify_scene PUBLIC curvify_kernel curvify_tinygltf PRIVATE curvify_warnings)
