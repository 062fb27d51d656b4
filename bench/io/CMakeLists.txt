# I/O benchmark: a generator for a 1M-vertex, 2M-triangle GLB and a read+write program,
# timed against gltf-transform by run.sh.
add_executable(curvify_bench_make_glb make_glb.cpp)
target_link_libraries(curvify_bench_make_glb PRIVATE curvify::io curvify_warnings)
add_executable(curvify_bench_copy copy.cpp)
target_link_libraries(curvify_bench_copy PRIVATE curvify::io curvify_warnings)
