# One folder per command-line tool; each stays thin and links lib/ modules.
foreach(dir curvify-samples curvify curvify-view curvify-inspect)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()

include(${PROJECT_SOURCE_DIR}/cmake/man.cmake)
