# curvify_kernel: curved-space math (STL only, double precision, no I/O) and the threads of
# one conversion (curvify/parallel.h).
add_library(curvify_kernel
  src/geometry.cpp
  src/matrix.cpp
  src/manifold.cpp
  src/isometry.cpp
  src/geodesic.cpp
  src/camera.cpp
  src/dynamics.cpp
  src/port.cpp
  src/deviation.cpp
  src/parallel.cpp)
add_library(curvify::kernel ALIAS curvify_kernel)
target_include_directories(curvify_kernel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(curvify_kernel PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
target_link_libraries(curvify_kernel PUBLIC Threads::Threads PRIVATE curvify_warnings)
# The kernel never reads errno; without it sqrt is a single instruction in the porting loops.
# Results are unchanged (no fast-math).
target_compile_options(curvify_kernel PRIVATE -fno-math-errno)
