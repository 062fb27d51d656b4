// The renderer's frame time (docs/benchmarks.md): a 1920x1080 lit frame of a 1M-triangle converted
// scene, steady state over an orbiting frame sequence, euclidean, hyperbolic and elliptic side by
// side in one run (goal: <= 1.0 s a frame; hyperbolic <= 1.15x and elliptic <= 2.2x Euclidean).
//
//   bench_render [--size WxH] [--frames N] [--warmup N] [--samples N] [--triangles N]
//                [--save PREFIX] [--write PREFIX] [--meter 0|1] [--gpu-order on|off|both]
//
// --gpu-order (ConvertOptions::gpu_order) both draws every geometry twice, in the converter's
// GPU order and without it, interleaved in one run (docs/benchmarks.md, "GPU order").
// --write PREFIX writes the converted scenes as PREFIX<geometry>.glb (the web viewer's benchmark,
// bench/web, draws the same files); with --frames 0 nothing is timed.
// Besides wall-clock seconds a frame it reports the process's CPU seconds a frame (llvmpipe's
// threads included): on a machine shared with other work, the CPU time moves much less than the
// wall clock. With --meter 1 (the default) it also times auto_exposure's low-resolution pass.
//
// The scene: a grid of UV spheres on a floor (a Euclidean scene of `triangles` triangles),
// converted with curvify_convert (refine none, so every geometry draws the same triangles) at
// the same radius, lit by two point lights.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "curvify/convert.h"
#include "curvify/io.h"
#include "curvify/render.h"
#include "frame_options.h"

using namespace curvify;

namespace {

// A UV sphere (radius 1) as a glTF mesh with POSITION and NORMAL; `slices` x `stacks` cells.
int add_sphere_mesh(Scene& s, int slices, int stacks, int material) {
  std::vector<float> p, n;
  std::vector<std::uint32_t> idx;
  const double pi = std::numbers::pi;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j <= slices; ++j) {
      const double th = pi * i / stacks, ph = 2 * pi * j / slices;
      const float u[3] = {float(std::sin(th) * std::sin(ph)), float(std::cos(th)),
                          float(std::sin(th) * std::cos(ph))};
      p.insert(p.end(), u, u + 3);
      n.insert(n.end(), u, u + 3);
    }
  auto at = [&](int i, int j) { return std::uint32_t(i * (slices + 1) + j); };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      idx.insert(idx.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      idx.insert(idx.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = material;
  prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, p));
  prim.attributes["NORMAL"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, n));
  prim.indices = s.add_accessor(AccessorData::from_indices(idx));
  s.document.meshes.emplace_back().primitives.push_back(prim);
  return int(s.document.meshes.size() - 1);
}

int add_material(Scene& s, double r, double g, double b) {
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorFactor = {r, g, b, 1};
  m.pbrMetallicRoughness.metallicFactor = 0;
  m.pbrMetallicRoughness.roughnessFactor = 0.5;
  s.document.materials.push_back(m);
  return int(s.document.materials.size() - 1);
}

// A Euclidean scene: a 10 x 10 grid of spheres (radius 0.4, spacing 1) on a floor, ~`triangles`.
Scene euclidean_scene(std::size_t triangles) {
  Scene s;
  s.document.asset.version = "2.0";
  s.document.scenes.emplace_back();
  s.document.defaultScene = 0;
  const int grid = 10;
  // Each sphere has 2 * slices * stacks triangles with slices = 2 stacks.
  const int stacks = std::max(4, int(std::sqrt(double(triangles) / (grid * grid) / 4)));
  const int sphere = add_sphere_mesh(s, 2 * stacks, stacks, add_material(s, 0.8, 0.3, 0.2));
  for (int i = 0; i < grid; ++i)
    for (int k = 0; k < grid; ++k) {
      tinygltf::Node node;
      node.mesh = sphere;
      node.translation = {i - (grid - 1) / 2.0, 0.4, k - (grid - 1) / 2.0};
      node.scale = {0.4, 0.4, 0.4};
      s.document.nodes.push_back(node);
      s.document.scenes[0].nodes.push_back(int(s.document.nodes.size() - 1));
    }
  {  // floor: a 40 x 40 grid of quads
    std::vector<float> p, n;
    std::vector<std::uint32_t> idx;
    const int cells = 40;
    for (int i = 0; i <= cells; ++i)
      for (int j = 0; j <= cells; ++j) {
        p.insert(p.end(), {float(-6 + 12.0 * j / cells), 0.0f, float(-6 + 12.0 * i / cells)});
        n.insert(n.end(), {0.0f, 1.0f, 0.0f});
      }
    auto at = [&](int i, int j) { return std::uint32_t(i * (cells + 1) + j); };
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells; ++j) {
        idx.insert(idx.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        idx.insert(idx.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = add_material(s, 0.7, 0.7, 0.7);
    prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, p));
    prim.attributes["NORMAL"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, n));
    prim.indices = s.add_accessor(AccessorData::from_indices(idx));
    s.document.meshes.emplace_back().primitives.push_back(prim);
    tinygltf::Node node;
    node.mesh = int(s.document.meshes.size() - 1);
    s.document.nodes.push_back(node);
    s.document.scenes[0].nodes.push_back(int(s.document.nodes.size() - 1));
  }
  // Two point lights.
  for (const auto& [x, y, z] :
       {std::array<double, 3>{-2, 3, 2}, std::array<double, 3>{3, 2.5, -2}}) {
    tinygltf::Light light;
    light.type = "point";
    light.color = {1, 1, 1};
    light.intensity = 8;
    s.document.lights.push_back(light);
    tinygltf::Node node;
    node.translation = {x, y, z};
    tinygltf::Value::Object ext;
    ext["light"] = tinygltf::Value(int(s.document.lights.size() - 1));
    node.extensions["KHR_lights_punctual"] = tinygltf::Value(ext);
    s.document.nodes.push_back(node);
    s.document.scenes[0].nodes.push_back(int(s.document.nodes.size() - 1));
  }
  s.document.extensionsUsed.push_back("KHR_lights_punctual");
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  bench::FrameOptions frame;
  int samples = 1;
  std::size_t triangles = 1'000'000;
  bool meter = true;
  std::string
      save;  // --save PREFIX: writes the last frame of each geometry as PREFIX<geometry>.png
  std::string write;  // --write PREFIX: writes the converted scenes as PREFIX<geometry>.glb
  std::string gpu_order = "on";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (frame.parse(argv[i], argv[i + 1]))
      continue;
    else if (!std::strcmp(argv[i], "--samples"))
      samples = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--triangles"))
      triangles = std::size_t(std::atof(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--save"))
      save = argv[i + 1];
    else if (!std::strcmp(argv[i], "--write"))
      write = argv[i + 1];
    else if (!std::strcmp(argv[i], "--gpu-order"))
      gpu_order = argv[i + 1];
    else if (!std::strcmp(argv[i], "--meter"))
      meter = std::atoi(argv[i + 1]) != 0;
  }
  const int width = frame.width, height = frame.height, frames = frame.frames,
            warmup = frame.warmup;
  try {
    HeadlessContext gl;
    std::printf("GL: %s\n", gl.description().c_str());
    const Scene source = euclidean_scene(triangles);
    struct Row {
      Geometry g;
      bool gpu_order = true;
      double seconds = 0, cpu = 0, meter = 0, meter_cpu = 0;
      std::size_t triangles = 0;
    };
    std::vector<Row> rows;
    for (const Geometry g : {Geometry::euclidean, Geometry::hyperbolic, Geometry::elliptic})
      for (const bool order : {false, true})
        if (gpu_order == "both" || (gpu_order == "on") == order) rows.push_back({g, order});
    std::vector<Scene> scenes;
    for (const Row& r : rows) {
      Scene s = source;
      ConvertOptions o;
      o.geometry = r.g;
      o.radius = 6.0;  // the floor spans +-1 curvature radius, the eye at 1.3: inside pi/2
      o.refine = Refine::none;
      o.gpu_order = r.gpu_order;
      convert_scene(s, o);
      if (!write.empty() && r.gpu_order == (gpu_order != "off"))
        write_scene(s, write + std::string(geometry_name(r.g)) + ".glb");
      scenes.push_back(std::move(s));
    }
    if (frames <= 0) return 0;
    RenderSettings rs;
    rs.width = width;
    rs.height = height;
    rs.samples = samples;
    // Interleave geometries frame by frame so that machine load hits all alike.
    std::vector<std::unique_ptr<Renderer>> renderers;
    std::vector<PosedScene> posed;
    std::vector<View> start;
    std::vector<Bounds> bounds;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      renderers.push_back(std::make_unique<Renderer>(scenes[i]));
      posed.push_back(pose_scene(scenes[i]));
      bounds.push_back(scene_bounds(scenes[i], posed[i]));
      // The same eye for all: above the front of the grid, looking at its centre.
      start.push_back(look_at_view(posed[i], {0, 3, 7}, {0, 0, 0}, {0, 1, 0}, 0.9, bounds[i]));
      rows[i].triangles = renderers[i]->drawn_triangles(posed[i]);
    }
    double checksum = 0;
    for (int k = 0; k < warmup + frames; ++k)
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const View view = orbit_view(posed[i], start[i], bounds[i], k, 48);
        if (meter) {
          const auto t0 = std::chrono::steady_clock::now();
          const double c0 = bench::cpu_seconds();
          checksum += auto_exposure(*renderers[i], posed[i], view, rs);
          const double dt =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (k >= warmup)
            rows[i].meter += dt / frames, rows[i].meter_cpu += (bench::cpu_seconds() - c0) / frames;
        }
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = bench::cpu_seconds();
        const Image image = renderers[i]->render(posed[i], view, rs);
        const double dt =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double dc = bench::cpu_seconds() - c0;
        checksum += image.rgba[image.rgba.size() / 2];
        if (k >= warmup) rows[i].seconds += dt / frames, rows[i].cpu += dc / frames;
        if (k == warmup + frames - 1 && !save.empty())
          write_image(image, save + std::string(geometry_name(rows[i].g)) + ".png");
      }
    std::printf("%dx%d, %d samples, lit, %d frames after %d warm-up (checksum %.3f)\n", width,
                height, samples, frames, warmup, checksum);
    std::printf(
        "| geometry | GPU order | triangles | s/frame | x first | cpu s/frame | x first |%s\n"
        "|---|---|---|---|---|---|---|%s\n",
        meter ? " meter s | meter cpu s |" : "", meter ? "---|---|" : "");
    for (const Row& r : rows) {
      std::printf("| %s | %s | %zu | %.3f | %.2f | %.3f | %.2f |",
                  std::string(geometry_name(r.g)).c_str(), r.gpu_order ? "on" : "off", r.triangles,
                  r.seconds, r.seconds / rows[0].seconds, r.cpu, r.cpu / rows[0].cpu);
      if (meter) std::printf(" %.3f | %.3f |", r.meter, r.meter_cpu);
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
  return 0;
}
