find_package(CGAL REQUIRED)
find_package(draco REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(curvify_io
  src/read.cpp
  src/gltf_reader.cpp
  src/gltf_writer.cpp
  src/accessor_layout.cpp
  src/draco_codec.cpp
  src/json_value.cpp
  src/uri.cpp
  src/obj_reader.cpp
  src/atomic_file.cpp
  # CGAL is costly to compile (~40 s, 1.4 GB a translation unit): it lives in this one file.
  src/polygon_triangulation.cpp)
add_library(curvify::io ALIAS curvify_io)
target_include_directories(curvify_io PUBLIC include PRIVATE src)
target_link_libraries(curvify_io PUBLIC curvify_scene PRIVATE CGAL::CGAL draco::draco nlohmann_json::nlohmann_json curvify_warnings)
