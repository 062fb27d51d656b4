// What the renderer benchmarks share: the frame options (--size WxH, --frames N, --warmup N)
// and the process's CPU clock (llvmpipe's threads included).
#pragma once

#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace curvify::bench {

struct FrameOptions {
  int width = 1920, height = 1080, frames = 6, warmup = 2;
  // Takes the option `name` with its `value` when it is one of the above.
  bool parse(const char* name, const char* value) {
    if (!std::strcmp(name, "--size")) return std::sscanf(value, "%dx%d", &width, &height), true;
    if (!std::strcmp(name, "--frames")) return frames = std::atoi(value), true;
    if (!std::strcmp(name, "--warmup")) return warmup = std::atoi(value), true;
    return false;
  }
};

inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace curvify::bench
