# bench_render: frame time of the preview renderer on a 1M-triangle converted scene.
if(NOT CURVIFY_BUILD_VIEWER OR NOT TARGET curvify_render OR NOT TARGET curvify_convert)
  return()
endif()
add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE curvify_render curvify_convert curvify_io curvify_warnings)

# bench_render_skinned: a skinned ~100k-triangle character's frame time against the same mesh
# drawn static (docs/benchmarks.md).
add_executable(bench_render_skinned skinned_bench.cpp)
target_link_libraries(bench_render_skinned PRIVATE curvify_render curvify_convert curvify_samples
                      curvify_warnings)
