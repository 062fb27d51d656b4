// curvify-view: options -> scene -> GL context -> frames -> images. See docs/viewer.md.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "view.h"

namespace curvify::view {
namespace {

RenderSettings settings_of(const Options& o) {
  RenderSettings s;
  s.width = o.width;
  s.height = o.height;
  s.samples = o.samples;
  s.background = o.background;
  s.shading = o.shading;
  s.ambient = o.ambient;
  s.exposure = o.exposure;
  s.fog_distance = o.fog;
  s.depth_aov = o.depth_aov;
  return s;
}

// Fails early (before a long render) when the output folder is missing or read-only.
void check_writable(const std::filesystem::path& output) {
  if (output.empty()) return;
  const std::filesystem::path dir = output.parent_path().empty() ? "." : output.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Failure{kOutput, output.string() + ": cannot write: folder " + dir.string() + " does not exist"};
  if (::access(dir.c_str(), W_OK) != 0)
    throw Failure{kOutput, output.string() + ": cannot write: folder " + dir.string() + " is not writable"};
}

void write(const Image& image, const std::filesystem::path& file) {
  try {
    write_image(image, file);
  } catch (const Error& e) {
    throw Failure{kOutput, e.what()};
  }
}

// OUT.png -> OUT_0007.png
std::filesystem::path numbered(const std::filesystem::path& out, int k) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "_%04d", k);
  return out.parent_path() / (out.stem().string() + digits + out.extension().string());
}

constexpr const char* kNothingDrawn =
    "no part of the scene lies in view between the near and far planes (check --camera, "
    "--eye/--target, --near/--far)";

// Source coordinates (source units) of a curved point: the inverse of the exponential mapping.
Vec3 source_point(const PosedScene& posed, const Point4& p) {
  return log_map(posed.geometry, p) * posed.radius;
}

int render_compare(const Options& o, const Scene& source, const RenderSettings& settings,
                   const WarningSink& warn) {
  std::vector<Scene> scenes;
  for (Geometry g : o.compare) scenes.push_back(convert_to(source, g, o, std::nullopt, warn));
  // One camera for all: --eye/--target, else the framing of the first geometry, carried to
  // the others through source coordinates (the same mapping that placed the scene).
  Options shared = o;
  if (!o.eye) {
    const PosedScene posed = pose_scene(scenes[0], o.time, warn);
    const View v = choose_view(o, scenes[0], posed, scene_bounds(scenes[0], posed));
    shared.eye = source_point(posed, v.world_from_camera * origin());
    shared.target = source_point(posed, scene_bounds(scenes[0], posed).center);
  }
  std::vector<Image> images;
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const PosedScene posed = pose_scene(scenes[i], o.time, warn);
    const View view = choose_view(shared, scenes[i], posed, scene_bounds(scenes[i], posed));
    Renderer renderer(scenes[i], warn);
    images.push_back(renderer.render(posed, view, settings));
    if (images.back().nothing_drawn)
      warn(o.output.string() + ": the " + std::string(geometry_name(posed.geometry)) +
           " cell draws nothing: " + kNothingDrawn);
    char label[96];
    std::snprintf(label, sizeof label, "%s  R=%.3g", std::string(geometry_name(posed.geometry)).c_str(),
                  posed.radius);
    labels.push_back(o.compare[i] == Geometry::euclidean ? "euclidean" : label);
  }
  write(compose_grid(images, labels, o.columns ? o.columns : int(images.size()), warn), o.output);
  return kOk;
}

int render_frames(const Options& o, const Scene& scene, const RenderSettings& settings,
                  const WarningSink& warn) {
  Renderer renderer(scene, warn);
  const PosedScene first = pose_scene(scene, o.time, warn);
  const Bounds bounds = scene_bounds(scene, first);
  const View start = choose_view(o, scene, first, bounds);
  const int n = std::max(o.frames, 1);
  std::vector<Image> frames;
  std::string ext = o.output.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool gif = ext == ".gif";
  int empty = 0, first_empty = -1;
  for (int k = 0; k < n; ++k) {
    // Animations play along the sequence; the camera follows its path.
    const PosedScene posed = k == 0 ? first : pose_scene(scene, o.time + k / o.fps, {});
    const View view = o.orbit ? orbit_view(posed, start, bounds, k, n)
                      : o.fly ? fly_view(posed, start, bounds, k, n)
                              : start;
    Image image = renderer.render(posed, view, settings);
    if (image.nothing_drawn && empty++ == 0) first_empty = k;
    if (o.frames == 0) {
      write(image, o.output);
    } else if (gif) {
      frames.push_back(std::move(image));
    } else {
      write(image, numbered(o.output, k));
    }
  }
  if (gif) {
    try {
      write_gif(frames, o.output, o.fps);
    } catch (const Error& e) {
      throw Failure{kOutput, e.what()};
    }
  }
  if (empty && o.frames == 0)
    warn(o.output.string() + ": the frame draws nothing: " + kNothingDrawn);
  else if (empty)
    warn(o.output.string() + ": " + std::to_string(empty) + " of " + std::to_string(n) +
         " frames draw nothing (the first: frame " + std::to_string(first_empty) +
         "): " + kNothingDrawn);
  return kOk;
}

int run(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  const WarningSink warn = [quiet = o.quiet](const std::string& m) {
    if (!quiet) std::fprintf(stderr, "curvify-view: warning: %s\n", m.c_str());
  };
  check_writable(o.output);
  Scene scene = load_source(o, warn);
  if (!o.camera.empty() && o.compare.empty()) {  // a missing camera fails before any GL work
    try {
      const PosedScene posed = pose_scene(scene, o.time);
      choose_view(o, scene, posed, Bounds{origin(), 1});
    } catch (const Error& e) {
      throw Failure{kInput, e.what()};
    }
  }
  if (o.window) return run_window(o, std::move(scene), warn);

  std::optional<HeadlessContext> gl;
  try {
    gl.emplace();
  } catch (const Error& e) {
    throw Failure{kNoGl, e.what()};
  }
  const RenderSettings settings = settings_of(o);
  try {
    if (!o.compare.empty()) return render_compare(o, scene, settings, warn);
    return render_frames(o, scene, settings, warn);
  } catch (const Error& e) {  // a scene the renderer cannot use
    throw Failure{kInput, e.what()};
  }
}

}  // namespace
}  // namespace curvify::view

int main(int argc, char** argv) {
  try {
    return curvify::view::run(argc, argv);
  } catch (const curvify::view::Failure& f) {
    std::fprintf(stderr, "curvify-view: %s\n", f.message.c_str());
    return f.code;
  }
}
