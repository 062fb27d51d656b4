// Running curvify-view as a pipeline would, for the command-line tests: the command and its
// output, a fixture with its own temporary folder, and images read back as 8-bit pixels.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_paths.h"
#include "test_scenes.h"

namespace curvify::testing {

namespace fs = std::filesystem;

// Tests that render skip, with the reason, where no EGL context can be made.
#define SKIP_WITHOUT_GL()                                                           \
  do {                                                                              \
    std::string why;                                                                \
    if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3: " << why; \
  } while (0)

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

// xvfb-run around the viewer. CURVIFY_SANITIZER_PRELOAD (set by scripts/test.sh --sanitize)
// keeps Mesa's GLX driver loaded: libGL unloads it at exit, and LeakSanitizer, no longer able
// to scan the driver's globals, would report the blocks they still point to as leaks.
inline const char* const kXvfb =
    "xvfb-run -a -s '-screen 0 640x480x24' env LD_PRELOAD=\"${CURVIFY_SANITIZER_PRELOAD:-}\"";

inline Result run_view(const std::string& arguments, const std::string& environment = "") {
  const std::string command =
      environment + " '" + std::string(CURVIFY_VIEW_EXE) + "' " + arguments + " 2>&1";
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), int(buffer.size()), pipe)) r.output += buffer.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A temporary folder per test, removed afterwards.
class ViewCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("curvify-view-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// An image read back as 8-bit channels (RGB or RGBA).
struct Pixels {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> data;
  const unsigned char* at(int x, int y) const {
    return &data[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels)];
  }
};
inline Pixels read_pixels(const fs::path& file) {
  Pixels p;
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) return p;
  p.width = in->spec().width, p.height = in->spec().height, p.channels = in->spec().nchannels;
  p.data.resize(std::size_t(p.width) * std::size_t(p.height) * std::size_t(p.channels));
  in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::UINT8, p.data.data());
  return p;
}
// Pixels that differ from the background (the top-left corner's colour) by more than 8 levels.
inline std::vector<bool> silhouette(const Pixels& p) {
  std::vector<bool> mask(std::size_t(p.width) * std::size_t(p.height));
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      int diff = 0;
      for (int c = 0; c < 3; ++c)
        diff = std::max(diff, std::abs(int(p.at(x, y)[c]) - int(p.data[std::size_t(c)])));
      mask[std::size_t(y) * std::size_t(p.width) + std::size_t(x)] = diff > 8;
    }
  return mask;
}

}  // namespace curvify::testing
