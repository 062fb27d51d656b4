# Conversion benchmarks (run.sh runs them all and prints the tables of docs/benchmarks.md):
# curvify_bench_refine (Google Benchmark: refinement and porting throughput, in memory) and
# curvify_bench_scenes (writes the quality scenes: floors far from the origin, a room).
add_executable(curvify_bench_refine bench_refine.cpp scenes.cpp)
target_link_libraries(curvify_bench_refine PRIVATE curvify_convert benchmark::benchmark_main
                      curvify_warnings)
add_executable(curvify_bench_scenes make_scenes.cpp scenes.cpp)
target_link_libraries(curvify_bench_scenes PRIVATE curvify_convert curvify_io curvify_warnings)
