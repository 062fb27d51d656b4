// MTL, through an OBJ that uses it: the input is in.mtl; in.obj is made for it (mtllib in.mtl,
// then a 'usemtl' and a face for each of the first 16 'newmtl' names found in the input, so
// that every material is built). Texture maps name files that are absent (warnings), or
// in.obj/in.mtl themselves.
#include <string>

#include "fuzz_support.h"

using namespace curvify;

namespace curvify::fuzz {

int mtl_one(const std::uint8_t* data, std::size_t size) {
  auto& ws = fuzz::Workspace::get();
  ws.put("in.mtl", {data, size});
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string obj = "mtllib in.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
  int materials = 0;
  for (std::size_t at = 0; at < text.size() && materials < 16;) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.substr(0, 7) != "newmtl " || line.find('\0') != std::string_view::npos) continue;
    std::string name(line.substr(7));
    while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
    obj += "usemtl " + name + "\nf 1/1/1 2/1/1 3/1/1\n";
    ++materials;
  }
  const auto file = ws.add("in.obj", fuzz::as_bytes(obj));
  Scene scene;
  if (!fuzz::run_checked([&] { scene = read_obj(file, fuzz::read_options()); })) return 0;
  fuzz::check_round_trip(scene, "out.glb");
  return 0;
}

}  // namespace curvify::fuzz

CURVIFY_FUZZ_ENTRY(mtl_one)
