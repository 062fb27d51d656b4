// Uses the installed library as an engine would: load a scene, convert it, save it, and
// check the result with the inspector.
#include <cstdio>

#include <curvify/convert.h>
#include <curvify/inspect.h>
#include <curvify/io.h>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer INPUT OUTPUT\n");
    return 1;
  }
  try {
    curvify::Scene scene = curvify::read_scene(argv[1]);
    curvify::ConvertOptions options;
    options.geometry = curvify::Geometry::hyperbolic;
    options.radius = 5.0;
    const curvify::ConvertReport report = curvify::convert_scene(scene, options);
    curvify::write_scene(scene, argv[2]);
    const curvify::InspectReport check = curvify::inspect_scene(curvify::read_scene(argv[2]));
    std::printf("triangles %zu -> %zu, checks %s\n", report.triangles_in, report.triangles_out,
                check.passed() ? "passed" : "FAILED");
    return check.passed() ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 3;
  }
}
