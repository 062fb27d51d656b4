# curvify_convert: exact tiny cases and the invariants over the test data (tests/data).
add_library(curvify_convert_checks STATIC convert_scenes.cpp convert_checks.cpp skinned_tube.cpp)
target_link_libraries(curvify_convert_checks PUBLIC curvify_convert PRIVATE curvify_warnings)

curvify_add_test(NAME curvify_convert_tests
  SOURCES convert_exact_test.cpp convert_refine_test.cpp convert_structures_test.cpp
          convert_animated_test.cpp convert_skin_poses_test.cpp
  LIBS curvify_convert_checks)

curvify_add_test(NAME curvify_convert_assets_tests
  SOURCES convert_assets_test.cpp passthrough_test.cpp
  LIBS curvify_convert_checks curvify_io)
# The asset invariants once more over ../shared/assets where it exists (label shared_assets).
curvify_add_shared_assets_test(NAME shared_assets_convert COMMAND curvify_convert_assets_tests TIMEOUT 2400)

# The same file for every ConvertOptions::threads.
curvify_add_test(NAME curvify_convert_threads_tests
  SOURCES convert_threads_test.cpp
  LIBS curvify_convert_checks curvify_io)

# ConvertOptions::gpu_order: applied, nothing drawn changes, deterministic.
find_package(meshoptimizer REQUIRED)
curvify_add_test(NAME curvify_gpu_order_tests
  SOURCES gpu_order_test.cpp
  LIBS curvify_convert_checks curvify_io meshoptimizer::meshoptimizer)
