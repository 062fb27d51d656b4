# Rendering tests: images measured against geometry (headless EGL; they skip without a display).
if(NOT CURVIFY_BUILD_VIEWER OR NOT TARGET curvify_render)
  return()
endif()
find_package(OpenImageIO REQUIRED)

curvify_add_test(NAME render_tests
  SOURCES render_test.cpp material_test.cpp distance_test.cpp look_test.cpp test_scenes.cpp
  LIBS curvify_render curvify_samples)

if(TARGET curvify-view AND TARGET curvify_io)
  curvify_add_test(NAME view_cli_tests
    SOURCES cli_test.cpp preview_test.cpp test_scenes.cpp
    LIBS curvify_render curvify_io curvify_scene curvify_tinygltf OpenImageIO::OpenImageIO)
  curvify_test_paths(view_cli_tests CURVIFY_VIEW_EXE=curvify-view)
  add_dependencies(view_cli_tests curvify-view)
endif()

if(TARGET curvify_convert AND TARGET curvify_io)
  curvify_add_test(NAME render_reference_tests
    SOURCES reference_test.cpp animated_test.cpp test_scenes.cpp
    LIBS curvify_render curvify_convert curvify_convert_checks curvify_io curvify_scene curvify_samples curvify_tinygltf OpenImageIO::OpenImageIO)
endif()
