// The whole convert path on small inputs: read (.gltf/.glb when the input starts like JSON or
// a GLB, else .obj), curvify::convert_scene with a low triangle limit, write .glb, read back.
// Geometry, placement and refinement are chosen from the input's size, so that mutations
// visit them all while every input stays reproducible on its own.
#include <cmath>

#include "curvify/convert.h"
#include "fuzz_support.h"

using namespace curvify;

namespace curvify::fuzz {

int convert_one(const std::uint8_t* data, std::size_t size) {
  std::size_t first = 0;
  while (first < size &&
         (data[first] == ' ' || data[first] == '\n' || data[first] == '\r' || data[first] == '\t'))
    ++first;
  const bool gltf =
      (first < size && data[first] == '{') ||
      (size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F');
  auto& ws = fuzz::Workspace::get();
  const auto file = ws.put(gltf ? "in.gltf" : "in.obj", {data, size});
  Scene scene;
  if (!fuzz::run_checked([&] { scene = read_scene(file, fuzz::read_options()); })) return 0;

  ConvertOptions options;
  const Geometry geometries[] = {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical,
                                 Geometry::euclidean};
  options.geometry = geometries[size % 4];
  options.placement = (size / 4) % 2 ? Placement::world : Placement::object;
  const Refine refines[] = {Refine::adaptive, Refine::compact, Refine::uniform, Refine::none};
  options.refine = refines[(size / 8) % 4];
  options.max_triangles = 20'000;
  if (!fuzz::run_checked([&] { convert_scene(scene, options); })) return 0;
  // What converts must be finite (the converter refuses what it cannot port) and read back.
  fuzz::check_round_trip(scene, "out.glb");
  return 0;
}

}  // namespace curvify::fuzz

CURVIFY_FUZZ_ENTRY(convert_one)
