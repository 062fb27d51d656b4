// curvify-view's table of contents: its options, and the stages main() calls in order.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "curvify/kernel.h"
#include "curvify/render.h"
#include "curvify/scene.h"

namespace curvify::view {

// Exit codes: the scheme every curvify tool shares (docs/exit-codes.md; also in --help).
enum Exit : int {
  kOk = 0,
  kUsage = 1,   // bad options or combinations
  kInput = 3,   // cannot read the input, not a curved file, no such camera, conversion failed
  kOutput = 4,  // cannot write an output image
  kNoGl = 5,    // no OpenGL 3.3 context (EGL, or a window)
};

// An error with its exit code; main prints "curvify-view: <message>" and exits with it.
struct Failure {
  Exit code;
  std::string message;
};

struct Options {
  std::filesystem::path input;
  std::filesystem::path output;  // required unless --window
  int width = 512, height = 512;
  std::array<float, 4> background{0.05f, 0.05f, 0.06f, 1.0f};
  int samples = 4;
  Shading shading = Shading::lit;
  double ambient = 0.03;
  std::optional<double> exposure;  // nullopt: auto (auto_exposure)
  double fog = 0;                  // source units, 0: none
  std::string camera;              // index or name
  std::optional<Vec3> eye, target, up;
  std::optional<double> fov_degrees;  // default 45, or the file camera's
  std::optional<double> near, far;    // source units
  std::optional<Geometry> geometry;   // convert in-process
  std::optional<double> radius, fit;  // for the conversion
  std::string refine;                 // for the conversion: adaptive|uniform|none (its default)
  bool depth_aov = false;
  std::vector<Geometry> compare;
  int columns = 0;  // --compare grid columns; 0: all in one row
  int frames = 0;
  bool orbit = false, fly = false;
  double fps = 24;
  double time = 0;
  bool window = false;
  int exit_after = 0;  // --window: close after this many frames (0: never)
  // --keys: scripted key presses for --window, one entry a frame ("w", "1", "+", "p", "esc";
  // "" for a frame without a key), for demos and tests.
  std::vector<std::string> keys;
  bool quiet = false;  // no warnings and no informational lines
};

// True for outputs that hold linear radiance (.exr): no exposure, no tone map.
bool linear_output(const std::filesystem::path& output);
// The frame settings of the options; the exposure is --exposure's number, or 1 until auto
// exposure measures it. EXR holds linear radiance: exposure 1, no tone map.
RenderSettings settings_of(const Options& o);

// "w*3,.,2" -> {"w", "w", "w", "", "2"}; throws Failure{kUsage} naming an unknown key.
std::vector<std::string> parse_key_script(const std::string& script);

// Parses argv; throws Failure{kUsage} with a one-line reason (help and version print and exit 0).
Options parse_options(int argc, char** argv);

// The scene to draw: read, and converted in-process when --geometry asks or the input is not
// curved (then --geometry is required). Throws Failure{kInput}.
Scene load_source(const Options& options, const WarningSink& warn);
// `source` converted to geometry g (its Euclidean fallback, when it is already curved), with
// options.fit/--refine and `radius` (else options.radius, else the source's or the converter's).
Scene convert_to(const Scene& source, Geometry g, const Options& options,
                 std::optional<double> radius, const WarningSink& warn);
bool can_convert();  // built with curvify_convert

// The view the options ask for: --camera, --eye/--target/--up, else the default framing.
View choose_view(const Options& options, const Scene& scene, const PosedScene& posed,
                 const Bounds& bounds);

// Interactive window (GLFW). `info` prints informational lines. Returns the exit code.
int run_window(const Options& options, Scene scene, const WarningSink& warn,
               const WarningSink& info);

}  // namespace curvify::view
