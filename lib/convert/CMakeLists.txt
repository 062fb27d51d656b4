# curvify_convert: porting, placements, adaptive refinement and the CURVIFY_curved_space format.

find_package(meshoptimizer REQUIRED)

add_library(curvify_convert
  src/convert.cpp
  src/placement.cpp
  src/skins.cpp
  src/skin_poses.cpp
  src/animations.cpp
  src/meshes.cpp
  src/meshes/prepare.cpp
  src/meshes/refine.cpp
  src/meshes/finish.cpp
  src/refine/build.cpp
  src/refine/cut.cpp
  src/refine/edit.cpp
  src/refine/adaptive.cpp
  src/refine/compact.cpp
  src/refine/output.cpp
  src/uniform.cpp
  src/lines.cpp
  src/refine_support.cpp
  src/attributes.cpp
  src/port.cpp
  src/morphs.cpp
  src/extras.cpp
  src/linear.cpp
  src/gpu_order.cpp)
add_library(curvify::convert ALIAS curvify_convert)
target_include_directories(curvify_convert PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(curvify_convert PUBLIC curvify_kernel curvify_scene
                      PRIVATE meshoptimizer::meshoptimizer curvify_warnings)
