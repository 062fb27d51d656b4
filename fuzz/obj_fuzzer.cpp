// OBJ: the input is a whole .obj file (any mtllib it names is absent: a warning), read with
// read_obj; what reads is written as .glb and must read back.
#include "fuzz_support.h"

using namespace curvify;

namespace curvify::fuzz {

int obj_one(const std::uint8_t* data, std::size_t size) {
  auto& ws = fuzz::Workspace::get();
  const auto file = ws.put("in.obj", {data, size});
  Scene scene;
  if (!fuzz::run_checked([&] { scene = read_obj(file, fuzz::read_options()); })) return 0;
  fuzz::check_round_trip(scene, "out.glb");
  return 0;
}

}  // namespace curvify::fuzz

CURVIFY_FUZZ_ENTRY(obj_one)
