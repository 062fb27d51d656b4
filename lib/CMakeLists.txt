# Modules, dependencies pointing one way:
#   kernel   curved-space math: exponential map, isometries, deviation measures (STL only)
#   scene    the in-memory scene (a glTF document plus decoded accessor data), its node tree
#            (curvify/node_tree.h) and the CURVIFY_curved_space format (curvify/curved_space.h)
#   io       reading glTF/GLB/OBJ into a scene and writing glTF/GLB (tinygltf, Draco, CGAL)
#   convert  porting, placements, adaptive refinement
#   inspect  checking a converted scene against the format's promises (OpenMesh)
#   render   the preview renderer (OpenGL through EGL/GLFW, OpenImageIO)
# Every module is required: a missing folder is a configure error, not a silently smaller build.
foreach(dir third_party kernel scene io convert inspect render)
  add_subdirectory(${dir})
endforeach()
