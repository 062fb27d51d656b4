// The frame time of a skinned character in curvify-view (issue 18: goal <= 1.3x the same mesh
// drawn static): the "skinned" feature scene of curvify-samples (a column of three boxes, two
// joints, one bending animation) refined to about `triangles` triangles, converted, drawn at
// 1920x1080 lit; each frame poses the scene at a new time (pose_scene: joint matrices on the
// CPU) and the vertex shader skins. Against it the same converted mesh with its curved skin and
// animation removed (drawn in its stored pose, no skinning), interleaved frame by frame.
//
//   bench_render_skinned [--size WxH] [--frames N] [--warmup N] [--triangles N] [--geometry G]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>

#include "curvify/convert.h"
#include "curvify/render.h"
#include "frame_options.h"
#include "scene_builder.h"

using namespace curvify;

namespace {

std::size_t triangles_of(const Scene& s) {
  std::size_t n = 0;
  for (const auto& m : s.document.meshes)
    for (const auto& p : m.primitives)
      if (p.indices >= 0) n += s.accessor(p.indices).count / 3;
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  bench::FrameOptions frame;
  double triangles = 100'000;
  std::string geometry = "hyperbolic";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (frame.parse(argv[i], argv[i + 1]))
      continue;
    else if (!std::strcmp(argv[i], "--triangles"))
      triangles = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--geometry"))
      geometry = argv[i + 1];
  }
  const int width = frame.width, height = frame.height, frames = frame.frames,
            warmup = frame.warmup;
  try {
    HeadlessContext gl;
    std::printf("GL: %s\n", gl.description().c_str());
    ConvertOptions o;
    o.geometry = parse_geometry(geometry).value_or(Geometry::hyperbolic);
    o.refine = Refine::uniform;
    o.fit_distance = 1.0;
    // Uniform refinement cuts every edge into pieces no longer than max_edge, so the triangle
    // count goes as max_edge^-2: from a coarse first try, two corrections reach `triangles`.
    Scene skinned;
    double convert_s = 0;
    o.max_edge = 0.05;
    for (int attempt = 0; attempt < 3; ++attempt) {
      skinned = samples::make_feature_scene("skinned");
      const auto t0 = std::chrono::steady_clock::now();
      convert_scene(skinned, o);
      convert_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double got = double(triangles_of(skinned));
      if (std::abs(got - triangles) < 0.05 * triangles) break;
      *o.max_edge *= std::sqrt(got / triangles);
    }
    Scene still = skinned;
    for (auto& skin : still.document.skins) skin.extensions.clear();
    still.document.animations.clear();
    RenderSettings rs;
    rs.width = width, rs.height = height, rs.samples = 1;
    Renderer skinned_renderer(skinned), still_renderer(still);
    const PosedScene rest = pose_scene(still);
    const Bounds bounds = scene_bounds(still, rest);
    const View view = default_view(rest, bounds, std::numbers::pi / 4, double(width) / height);
    double seconds[2] = {0, 0}, cpu[2] = {0, 0}, coverage[2] = {0, 0};
    for (int k = 0; k < warmup + frames; ++k)
      for (int which = 0; which < 2; ++which) {
        const auto f0 = std::chrono::steady_clock::now();
        const double c0 = bench::cpu_seconds();
        // The skinned column bends back and forth over its animation (keys at 0, 1, 2 s).
        const PosedScene posed =
            which == 0 ? pose_scene(skinned, 2.0 * k / (warmup + frames)) : pose_scene(still);
        const Image image =
            (which == 0 ? skinned_renderer : still_renderer).render(posed, view, rs);
        // The share of pixels the column covers (not the corner's background colour).
        std::size_t covered = 0;
        for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4)
          covered += image.rgba[i] != image.rgba[0] || image.rgba[i + 1] != image.rgba[1] ||
                     image.rgba[i + 2] != image.rgba[2];
        coverage[which] = double(covered) / (image.rgba.size() / 4);
        if (k >= warmup) {
          seconds[which] +=
              std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count() / frames;
          cpu[which] += (bench::cpu_seconds() - c0) / frames;
        }
      }
    std::printf(
        "%s, %zu triangles (converted in %.2f s), %dx%d, %d frames after %d warm-up; the "
        "column covers %.0f%% (skinned) and %.0f%% (static) of the last frame\n",
        geometry.c_str(), triangles_of(skinned), convert_s, width, height, frames, warmup,
        100 * coverage[0], 100 * coverage[1]);
    std::printf("| draw | s/frame | x static | cpu s/frame | x static |\n|---|---|---|---|---|\n");
    std::printf("| skinned (posed each frame) | %.3f | %.2f | %.3f | %.2f |\n", seconds[0],
                seconds[0] / seconds[1], cpu[0], cpu[0] / cpu[1]);
    std::printf("| static | %.3f | 1.00 | %.3f | 1.00 |\n", seconds[1], cpu[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render_skinned: %s\n", e.what());
    return 1;
  }
  return 0;
}
