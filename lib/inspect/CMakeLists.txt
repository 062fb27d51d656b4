find_package(nlohmann_json REQUIRED)
find_package(OpenMesh REQUIRED)  # without a version: the Debian package has none
find_package(valijson REQUIRED)
# The extension's schema is compiled in (src/schema.cpp), so the inspector validates against the
# very file the docs publish; editing it reconfigures.
set(curvify_schema ${PROJECT_SOURCE_DIR}/docs/curved_space.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${curvify_schema})
file(READ ${curvify_schema} CURVIFY_SCHEMA_TEXT)
configure_file(src/schema_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/schema_text.cpp @ONLY)
add_library(curvify_inspect src/inspect.cpp src/report.cpp src/connectivity.cpp src/schema.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/schema_text.cpp)
add_library(curvify::inspect ALIAS curvify_inspect)
target_include_directories(curvify_inspect PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(curvify_inspect PUBLIC curvify_kernel curvify_scene
                      PRIVATE OpenMeshCore nlohmann_json::nlohmann_json valijson curvify_warnings)
