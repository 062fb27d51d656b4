# curvify_render: the preview renderer (OpenGL 3.3 core through EGL, OpenImageIO for images).
if(NOT CURVIFY_BUILD_VIEWER)
  return()
endif()
if(NOT TARGET curvify_kernel OR NOT TARGET curvify_scene)
  message(STATUS "curvify_render: skipped (needs curvify_kernel and curvify_scene)")
  return()
endif()

find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenImageIO REQUIRED)

add_library(curvify_render
  src/context.cpp
  src/pose.cpp
  src/view.cpp
  src/shaders.cpp
  src/gpu_scene.cpp
  src/renderer.cpp
  src/look.cpp
  src/image.cpp)
add_library(curvify::render ALIAS curvify_render)
target_include_directories(curvify_render PUBLIC include PRIVATE src)
target_link_libraries(curvify_render
  PUBLIC curvify_kernel curvify_scene
  PRIVATE OpenGL::OpenGL OpenGL::EGL OpenImageIO::OpenImageIO curvify_warnings)
