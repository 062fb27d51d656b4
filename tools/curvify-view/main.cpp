// curvify-view: options -> scene -> GL context -> frames -> images. See docs/viewer.md.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "view.h"

namespace curvify::view {

bool linear_output(const std::filesystem::path& output) {
  std::string ext = output.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr";
}

RenderSettings settings_of(const Options& o) {
  RenderSettings s;
  s.width = o.width;
  s.height = o.height;
  s.samples = o.samples;
  s.background = o.background;
  s.shading = o.shading;
  s.ambient = o.ambient;
  const bool linear = linear_output(o.output);
  s.exposure = linear ? 1 : o.exposure.value_or(1);
  s.tone_map = linear ? ToneMap::linear : ToneMap::aces_filmic;
  s.fog_distance = o.fog;
  s.depth_aov = o.depth_aov;
  return s;
}

namespace {

// Auto exposure applies to lit display output without --exposure.
bool auto_exposed(const Options& o) {
  return !o.exposure && !linear_output(o.output) && o.shading == Shading::lit;
}

// Fails early (before a long render) when the output folder is missing or read-only.
void check_writable(const std::filesystem::path& output) {
  if (output.empty()) return;
  const std::filesystem::path dir = output.parent_path().empty() ? "." : output.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw Failure{kOutput,
                  output.string() + ": cannot write: folder " + dir.string() + " does not exist"};
  if (::access(dir.c_str(), W_OK) != 0)
    throw Failure{kOutput,
                  output.string() + ": cannot write: folder " + dir.string() + " is not writable"};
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

int render_compare(const Options& o, const Scene& source, RenderSettings settings,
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
  std::vector<PosedScene> posed;
  std::vector<View> views;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    posed.push_back(pose_scene(scenes[i], o.time, warn));
    views.push_back(choose_view(shared, scenes[i], posed[i], scene_bounds(scenes[i], posed[i])));
  }
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (const Scene& s : scenes) renderers.push_back(std::make_unique<Renderer>(s, warn));
  // One exposure for the grid, so that the geometries compare fairly: measured on the Euclidean
  // cell when there is one (then it does not depend on the radius), else on the first.
  if (auto_exposed(o)) {
    const auto reference = std::find(o.compare.begin(), o.compare.end(), Geometry::euclidean);
    const std::size_t r =
        reference == o.compare.end() ? 0 : std::size_t(reference - o.compare.begin());
    settings.exposure = auto_exposure(*renderers[r], posed[r], views[r], settings);
  }
  std::vector<Image> images;
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    images.push_back(renderers[i]->render(posed[i], views[i], settings));
    const PosedScene& posed_i = posed[i];
    if (images.back().nothing_drawn)
      warn(o.output.string() + ": the " + std::string(geometry_name(posed_i.geometry)) +
           " cell draws nothing: " + kNothingDrawn);
    char label[96];
    std::snprintf(label, sizeof label, "%s  R=%.3g",
                  std::string(geometry_name(posed_i.geometry)).c_str(), posed_i.radius);
    labels.push_back(o.compare[i] == Geometry::euclidean ? "euclidean" : label);
  }
  write(compose_grid(images, labels, o.columns ? o.columns : int(images.size()), warn), o.output);
  return kOk;
}

int render_frames(const Options& o, const Scene& scene, RenderSettings settings,
                  const WarningSink& warn) {
  Renderer renderer(scene, warn);
  const PosedScene first = pose_scene(scene, o.time, warn);
  const Bounds bounds = scene_bounds(scene, first);
  const View start = choose_view(o, scene, first, bounds);
  const int n = std::max(o.frames, 1);
  auto view_of = [&](const PosedScene& posed, int k) {
    return o.orbit ? orbit_view(posed, start, bounds, k, n)
           : o.fly ? fly_view(posed, start, bounds, k, n)
                   : start;
  };
  auto posed_at = [&](int k) { return k == 0 ? first : pose_scene(scene, o.time + k / o.fps, {}); };
  // One exposure for the sequence (no flicker): the smallest auto exposure of up to
  // kExposureSamples frames spread evenly over it (frames k n / 8, k = 0..7).
  if (auto_exposed(o)) {
    constexpr int kExposureSamples = 8;
    double exposure = 0;
    int last = -1;
    for (int i = 0; i < kExposureSamples; ++i) {
      const int k = i * n / kExposureSamples;
      if (k == last) continue;
      last = k;
      const PosedScene posed = posed_at(k);
      const double e = auto_exposure(renderer, posed, view_of(posed, k), settings);
      exposure = exposure == 0 ? e : std::min(exposure, e);
    }
    settings.exposure = exposure;
  }
  std::vector<Image> frames;
  std::string ext = o.output.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool gif = ext == ".gif";
  int empty = 0, first_empty = -1;
  for (int k = 0; k < n; ++k) {
    // Animations play along the sequence; the camera follows its path.
    const PosedScene posed = posed_at(k);
    Image image = renderer.render(posed, view_of(posed, k), settings);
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
  const WarningSink info = [quiet = o.quiet](const std::string& m) {
    if (!quiet) std::fprintf(stderr, "curvify-view: %s\n", m.c_str());
  };
  if (o.exposure && linear_output(o.output))
    warn("--exposure does not apply to " + o.output.string() +
         ": EXR holds the linear radiance, unscaled");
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
  if (o.window) return run_window(o, std::move(scene), warn, info);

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
