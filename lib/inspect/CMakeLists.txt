find_package(nlohmann_json REQUIRED)
find_package(OpenMesh REQUIRED)  # without a version: the Debian package has none
add_library(curvify_inspect src/inspect.cpp src/animated.cpp src/report.cpp src/connectivity.cpp)
add_library(curvify::inspect ALIAS curvify_inspect)
target_include_directories(curvify_inspect PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(curvify_inspect PUBLIC curvify_kernel curvify_scene
                      PRIVATE OpenMeshCore nlohmann_json::nlohmann_json curvify_warnings)
