curvify_add_test(NAME kernel_tests
  SOURCES kernel_exact_test.cpp kernel_property_test.cpp kernel_edge_test.cpp deviation_measure_test.cpp
  LIBS curvify_kernel)
