# Installation: the tools, the library with its headers, and a CMake package so that
#   find_package(curvify)
# gives the library target curvify::curvify (kernel, scene, io, convert, inspect) and the
# function curvify_convert() (cmake/curvifyConvert.cmake), which adds one build rule per asset.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(curvify_library_modules curvify_kernel curvify_scene curvify_tinygltf curvify_io curvify_convert
                            curvify_inspect)
foreach(module IN LISTS curvify_library_modules)
  if(NOT TARGET ${module})
    message(FATAL_ERROR "install: library module ${module} is missing")
  endif()
endforeach()

# One target for consumers that links every module (static libraries, dependencies in order).
add_library(curvify_library INTERFACE)
set_target_properties(curvify_library PROPERTIES EXPORT_NAME curvify)
target_link_libraries(curvify_library INTERFACE ${curvify_library_modules})
add_library(curvify::curvify ALIAS curvify_library)

foreach(module IN LISTS curvify_library_modules)
  string(REPLACE "curvify_" "" short ${module})
  set_target_properties(${module} PROPERTIES EXPORT_NAME ${short})
endforeach()
set_target_properties(curvify_warnings PROPERTIES EXPORT_NAME warnings)

install(TARGETS ${curvify_library_modules} curvify_library curvify_warnings
        EXPORT curvifyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(module kernel scene io convert inspect)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()

# The tools. The converter is exported too, as curvify::converter, for curvify_convert().
set_target_properties(curvify PROPERTIES EXPORT_NAME converter)
install(TARGETS curvify EXPORT curvifyTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(tool curvify-inspect curvify-view curvify-samples)
  if(TARGET ${tool})
    install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/curvify)
install(EXPORT curvifyTargets NAMESPACE curvify:: DESTINATION ${config_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/curvifyConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/curvifyConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/curvifyConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/curvifyConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/curvifyConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/curvifyConvert.cmake
        DESTINATION ${config_dir})
