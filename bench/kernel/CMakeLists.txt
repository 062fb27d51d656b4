add_executable(bench_kernel bench_port.cpp)
target_link_libraries(bench_kernel PRIVATE curvify_kernel benchmark::benchmark_main curvify_warnings)

# The candy-wrapper measurement of docs/math.md ("Skinning blends"): prints a table.
add_executable(curvify_candy_wrapper candy_wrapper.cpp)
target_link_libraries(curvify_candy_wrapper PRIVATE curvify_kernel curvify_warnings)
