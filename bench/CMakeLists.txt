find_package(benchmark REQUIRED)
foreach(dir kernel io convert render)
  add_subdirectory(${dir})
endforeach()
