find_package(CGAL REQUIRED)
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(curvify_io
  src/read.cpp
  src/gltf/read_gltf.cpp
  src/gltf/container.cpp
  src/gltf/json_checks.cpp
  src/gltf/document.cpp
  src/gltf/meshopt_views.cpp
  src/gltf/write_gltf.cpp
  src/gltf/write_layout.cpp
  src/gltf/write_draco.cpp
  src/gltf/write_meshopt.cpp
  src/gltf/write_json.cpp
  src/accessor_layout.cpp
  src/draco_codec.cpp
  src/draco_header.cpp
  src/json_value.cpp
  src/uri.cpp
  src/obj/obj_parse.cpp
  src/obj/mtl.cpp
  src/obj/obj_scene.cpp
  src/atomic_file.cpp
  src/referenced_files.cpp
  # CGAL is costly to compile (~40 s, 1.4 GB a translation unit): it lives in this one file.
  src/polygon_triangulation.cpp)
add_library(curvify::io ALIAS curvify_io)
target_include_directories(curvify_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
# Draco statically: libdraco.so bundles a tinygltf of its own, and an executable whose link
# line met it before libcurvify_tinygltf.a would call that copy (and crash). From the static
# archive the linker takes only the codec objects we use. draco::draco_static reaches the link
# line through curvify_tinygltf (lib/third_party/CMakeLists.txt), which puts it after ours;
# its headers are in /usr/include.
target_link_libraries(curvify_io PUBLIC curvify_scene PRIVATE CGAL::CGAL
                      meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json curvify_warnings)
