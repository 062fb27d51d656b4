# Modules, dependencies pointing one way:
#   kernel   curved-space math (STL only)
#   scene    the in-memory scene (a glTF document plus decoded accessor data)
#   io       reading glTF/GLB/OBJ into a scene and writing glTF/GLB (tinygltf, Draco, CGAL)
#   convert  porting, placements, adaptive refinement, the CURVIFY_curved_space format
#   render   the preview renderer (OpenGL through EGL/GLFW, OpenImageIO)
foreach(dir third_party kernel scene io convert inspect render)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
