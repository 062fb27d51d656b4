// glTF JSON (.gltf text): the input is the whole file, read with read_gltf; what reads is
// written as .gltf and .glb and must read back.
#include "fuzz_support.h"

using namespace curvify;

namespace curvify::fuzz {

int gltf_one(const std::uint8_t* data, std::size_t size) {
  auto& ws = fuzz::Workspace::get();
  const auto file = ws.put("in.gltf", {data, size});
  Scene scene;
  if (!fuzz::run_checked([&] { scene = read_gltf(file, fuzz::read_options()); })) return 0;
  fuzz::check_round_trip(scene, "out.gltf");
  fuzz::check_round_trip(scene, "out.glb");
  return 0;
}

}  // namespace curvify::fuzz

CURVIFY_FUZZ_ENTRY(gltf_one)
