// The GLB container: the input is a whole .glb file (header, JSON chunk, BIN chunk, other
// chunks), read with read_gltf; what reads is written as .glb and must read back.
#include "fuzz_support.h"

using namespace curvify;

namespace curvify::fuzz {

int glb_one(const std::uint8_t* data, std::size_t size) {
  auto& ws = fuzz::Workspace::get();
  const auto file = ws.put("in.glb", {data, size});
  Scene scene;
  if (!fuzz::run_checked([&] { scene = read_gltf(file, fuzz::read_options()); })) return 0;
  fuzz::check_round_trip(scene, "out.glb");
  return 0;
}

}  // namespace curvify::fuzz

CURVIFY_FUZZ_ENTRY(glb_one)
