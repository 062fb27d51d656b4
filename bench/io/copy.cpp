// Reads a scene and writes it again (what `gltf-transform copy` does), reporting the time of
// each step and the peak resident memory. Usage: curvify_bench_copy IN OUT
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "curvify/io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: curvify_bench_copy IN OUT\n";
    return 2;
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  try {
    const curvify::Scene scene = curvify::read_scene(argv[1]);
    const auto t1 = clock::now();
    curvify::write_scene(scene, argv[2]);
    const auto t2 = clock::now();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
    std::printf("read %.1f ms, write %.1f ms, total %.1f ms, peak RSS %.1f MiB\n", ms(t1 - t0),
                ms(t2 - t1), ms(t2 - t0), double(usage.ru_maxrss) / 1024.0);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
