# One folder per command-line tool; each stays thin and links lib/ modules.
foreach(dir curvify-samples curvify curvify-view curvify-inspect)
  add_subdirectory(${dir})
endforeach()

include(${PROJECT_SOURCE_DIR}/cmake/man.cmake)
