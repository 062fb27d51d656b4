curvify_add_test(NAME kernel_tests
  SOURCES kernel_exact_test.cpp kernel_property_test.cpp kernel_edge_test.cpp deviation_measure_test.cpp
          port_paths_test.cpp
  LIBS curvify_kernel)
# port_paths_test.cpp compares the kernel's porting paths (lib/kernel/src/port_paths.h).
target_include_directories(kernel_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/kernel/src)
