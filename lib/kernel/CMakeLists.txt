# curvify_kernel: curved-space math (STL only, double precision, no I/O; SLEEF for the vectorized
# porting) and the threads of one conversion (curvify/parallel.h).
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

# Vectorized porting (port_avx2.cpp, port_avx512.cpp): SLEEF's vector sin, cos and expm1, each
# file compiled for its instruction set alone and called only where the CPU has it (port.cpp
# asks at run time), so the library still runs on any x86-64. -ffp-contract=off keeps every
# operation the scalar path's: the paths differ only by SLEEF's functions against libm's.
option(CURVIFY_SIMD "Vectorized porting on x86-64 (AVX2, AVX-512; needs SLEEF, libsleef-dev)" ON)
if(CURVIFY_SIMD AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  find_path(SLEEF_INCLUDE_DIR sleef.h)
  find_library(SLEEF_LIBRARY sleef)
  if(NOT SLEEF_INCLUDE_DIR OR NOT SLEEF_LIBRARY)
    message(FATAL_ERROR "SLEEF not found: install libsleef-dev (scripts/setup.sh) or configure "
                        "with -DCURVIFY_SIMD=OFF for the scalar porting alone")
  endif()
  target_sources(curvify_kernel PRIVATE src/port_avx2.cpp src/port_avx512.cpp)
  set_source_files_properties(src/port_avx2.cpp PROPERTIES COMPILE_OPTIONS
                              "-mavx2;-mfma;-ffp-contract=off")
  set_source_files_properties(src/port_avx512.cpp PROPERTIES COMPILE_OPTIONS
                              "-mavx512f;-mavx512dq;-mfma;-ffp-contract=off")
  target_compile_definitions(curvify_kernel PRIVATE CURVIFY_SIMD_PORT)
  target_include_directories(curvify_kernel PRIVATE ${SLEEF_INCLUDE_DIR})
  target_link_libraries(curvify_kernel PRIVATE ${SLEEF_LIBRARY})
endif()
