# curvify-view: the preview renderer's command-line tool.
if(NOT CURVIFY_BUILD_VIEWER OR NOT TARGET curvify_render OR NOT TARGET curvify_io)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(glfw3 QUIET)

add_executable(curvify-view main.cpp options.cpp source.cpp window.cpp)
# curvify_scene and curvify_tinygltf right after curvify_io: libdraco.so bundles another
# tinygltf, and if it came first on the link line the reader would call that one (and crash).
target_link_libraries(curvify-view PRIVATE curvify_render curvify_io curvify_scene curvify_tinygltf
                      CLI11::CLI11 curvify_warnings)
if(TARGET curvify_convert)
  target_link_libraries(curvify-view PRIVATE curvify_convert)
  target_compile_definitions(curvify-view PRIVATE CURVIFY_VIEW_CONVERT)
endif()
if(TARGET glfw)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL)
  target_link_libraries(curvify-view PRIVATE glfw OpenGL::OpenGL)
  target_compile_definitions(curvify-view PRIVATE CURVIFY_VIEW_WINDOW)
else()
  message(STATUS "curvify-view: no GLFW, --window disabled")
endif()
