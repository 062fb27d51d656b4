// EXT_meshopt_compression payloads inside glTF: the input's first byte picks a layout (the
// POSITION view's stride, filter and accessor, and the indices' mode and size), the next two
// and two more bytes the vertex and triangle counts the views declare, and the rest is split
// between the compressed vertex and index data of a .glb built around them (the uncompressed
// views lie in a fallback buffer without data, as gltfpack writes them). What reads is
// written again and must read back.
#include <algorithm>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"

using namespace curvify;
using nlohmann::json;

namespace {

struct Layout {
  int stride;
  const char* filter;
  int component_type;  // POSITION's
  bool normalized;
};

const Layout kLayouts[] = {
    {12, "NONE", 5126, false},      // float
    {8, "NONE", 5123, false},       // KHR_mesh_quantization, integer (gltfpack's default)
    {8, "OCTAHEDRAL", 5122, true},  // the filters on a VEC3 of 4 shorts a vertex
    {8, "QUATERNION", 5122, true}, {12, "EXPONENTIAL", 5126, false}, {4, "OCTAHEDRAL", 5120, true},
};
const char* const kIndexModes[] = {"TRIANGLES", "INDICES"};

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(std::uint8_t(v >> (8 * k)));
}

}  // namespace

namespace curvify::fuzz {

std::vector<std::uint8_t> meshopt_glb(const MeshoptInput& in) {
  const Layout& layout = kLayouts[in.selector % std::size(kLayouts)];
  const char* index_mode = kIndexModes[(in.selector / std::size(kLayouts)) % 2];
  const int index_size = (in.selector / (2 * std::size(kLayouts))) % 2 ? 4 : 2;
  const std::size_t vertex_count = std::max<std::size_t>(in.vertices, 1);
  const std::size_t index_count = std::max<std::size_t>(in.triangles, 1) * 3;
  std::vector<std::uint8_t> bin = in.vertex_data;
  bin.resize((bin.size() + 3) / 4 * 4, 0);
  const std::size_t index_offset = bin.size();
  bin.insert(bin.end(), in.index_data.begin(), in.index_data.end());
  if (bin.empty()) bin.push_back(0);  // a buffer holds >= 1 byte
  const std::size_t vertex_bytes = vertex_count * std::size_t(layout.stride);
  const std::size_t index_bytes = index_count * std::size_t(index_size);
  json position = {{"bufferView", 0},
                   {"componentType", layout.component_type},
                   {"count", vertex_count},
                   {"type", "VEC3"}};
  if (layout.normalized) position["normalized"] = true;
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"EXT_meshopt_compression", "KHR_mesh_quantization"}},
      {"extensionsRequired", {"EXT_meshopt_compression", "KHR_mesh_quantization"}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
      {"accessors",
       {position,
        {{"bufferView", 1},
         {"componentType", index_size == 2 ? 5123 : 5125},
         {"count", index_count},
         {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 1},
         {"byteLength", vertex_bytes},
         {"byteStride", layout.stride},
         {"extensions",
          {{"EXT_meshopt_compression",
            {{"buffer", 0},
             {"byteOffset", 0},
             {"byteLength", std::max<std::size_t>(in.vertex_data.size(), 1)},
             {"byteStride", layout.stride},
             {"count", vertex_count},
             {"mode", "ATTRIBUTES"},
             {"filter", layout.filter}}}}}},
        {{"buffer", 1},
         {"byteOffset", (vertex_bytes + 3) / 4 * 4},
         {"byteLength", index_bytes},
         {"extensions",
          {{"EXT_meshopt_compression",
            {{"buffer", 0},
             {"byteOffset", index_offset},
             {"byteLength", std::max<std::size_t>(in.index_data.size(), 1)},
             {"byteStride", index_size},
             {"count", index_count},
             {"mode", index_mode}}}}}}}},
      {"buffers",
       {{{"byteLength", bin.size()}},
        {{"byteLength", (vertex_bytes + 3) / 4 * 4 + index_bytes},
         {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}}},
  };
  if (in.index_data.empty())
    doc["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["byteOffset"] = 0;
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  bin.resize((bin.size() + 3) / 4 * 4, 0);
  std::vector<std::uint8_t> glb;
  put_u32(glb, 0x46546C67);
  put_u32(glb, 2);
  put_u32(glb, std::uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  put_u32(glb, std::uint32_t(text.size()));
  put_u32(glb, 0x4E4F534A);
  glb.insert(glb.end(), text.begin(), text.end());
  put_u32(glb, std::uint32_t(bin.size()));
  put_u32(glb, 0x004E4942);
  glb.insert(glb.end(), bin.begin(), bin.end());
  return glb;
}

int meshopt_one(const std::uint8_t* data, std::size_t size) {
  if (size < 7) return 0;
  MeshoptInput in;
  in.selector = data[0];
  in.vertices = std::size_t(data[1]) | std::size_t(data[2]) << 8;
  in.triangles = std::size_t(data[3]) | std::size_t(data[4]) << 8;
  const std::size_t split =
      std::min<std::size_t>(std::size_t(data[5]) | std::size_t(data[6]) << 8, size - 7);
  in.vertex_data.assign(data + 7, data + 7 + split);
  in.index_data.assign(data + 7 + split, data + size);
  const std::vector<std::uint8_t> glb = meshopt_glb(in);
  auto& ws = fuzz::Workspace::get();
  const auto file = ws.put("in.glb", glb);
  Scene scene;
  if (!fuzz::run_checked([&] { scene = read_gltf(file, fuzz::read_options()); })) return 0;
  fuzz::check_round_trip(scene, "out.glb");
  return 0;
}

}  // namespace curvify::fuzz

CURVIFY_FUZZ_ENTRY(meshopt_one)
