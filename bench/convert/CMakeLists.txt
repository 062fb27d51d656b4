# Conversion benchmarks (run.sh runs them all and prints the tables of docs/benchmarks.md):
# curvify_bench_refine (Google Benchmark: refinement and porting throughput, in memory) and
# curvify_bench_scenes (writes the quality scenes: floors far from the origin, a room).
add_executable(curvify_bench_refine bench_refine.cpp scenes.cpp)
target_link_libraries(curvify_bench_refine PRIVATE curvify_convert benchmark::benchmark_main
                      curvify_warnings)
add_executable(curvify_bench_scenes make_scenes.cpp scenes.cpp)
target_link_libraries(curvify_bench_scenes PRIVATE curvify_convert curvify_io curvify_warnings)
find_package(meshoptimizer REQUIRED)
add_executable(curvify_bench_gpu_order gpu_order_stats.cpp)
target_link_libraries(curvify_bench_gpu_order PRIVATE curvify_io meshoptimizer::meshoptimizer
                      curvify_warnings)
# Welding: meshopt_generateVertexRemap against the refiner's and the OBJ reader's hashing.
add_executable(curvify_bench_weld bench_weld.cpp)
target_include_directories(curvify_bench_weld PRIVATE ${PROJECT_SOURCE_DIR}/lib/convert/src
                           ${PROJECT_SOURCE_DIR}/lib/io/src)
target_link_libraries(curvify_bench_weld PRIVATE curvify_convert curvify_io
                      meshoptimizer::meshoptimizer benchmark::benchmark_main curvify_warnings)
