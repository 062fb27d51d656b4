// Draco payloads inside glTF: the input's first byte picks a primitive layout (the attribute
// ids of the sample assets' Draco meshes, and the indices' component type); the rest is the
// bytes of the KHR_draco_mesh_compression buffer view of a .glb built around it. What reads
// is written again, plain and Draco-compressed, and must read back.
#include <algorithm>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"

using namespace curvify;
using nlohmann::json;

namespace {

struct Attribute {
  const char* name;
  int component_type;
  const char* type;
};

// Attribute order = Draco unique id, as in Box, Duck, RiggedSimple, CesiumMan, WaterBottle.
const std::vector<std::vector<Attribute>> kLayouts = {
    {{"NORMAL", 5126, "VEC3"}, {"POSITION", 5126, "VEC3"}},
    {{"NORMAL", 5126, "VEC3"}, {"POSITION", 5126, "VEC3"}, {"TEXCOORD_0", 5126, "VEC2"}},
    {{"JOINTS_0", 5123, "VEC4"},
     {"NORMAL", 5126, "VEC3"},
     {"POSITION", 5126, "VEC3"},
     {"WEIGHTS_0", 5126, "VEC4"}},
    {{"JOINTS_0", 5123, "VEC4"},
     {"NORMAL", 5126, "VEC3"},
     {"POSITION", 5126, "VEC3"},
     {"TEXCOORD_0", 5126, "VEC2"},
     {"WEIGHTS_0", 5126, "VEC4"}},
    {{"TEXCOORD_0", 5126, "VEC2"},
     {"NORMAL", 5126, "VEC3"},
     {"TANGENT", 5126, "VEC4"},
     {"POSITION", 5126, "VEC3"}},
};
const int kIndexTypes[] = {5121, 5123, 5125};

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(std::uint8_t(v >> (8 * k)));
}

}  // namespace

namespace curvify::fuzz {

// The .glb around a fuzzer input (size > 0); tests/reliability/draco_header_test.cpp uses it too.
std::vector<std::uint8_t> draco_glb(const std::uint8_t* data, std::size_t size) {
  const unsigned selector = data[0];
  const auto& layout = kLayouts[selector % kLayouts.size()];
  const int index_type = kIndexTypes[(selector / kLayouts.size()) % 3];
  std::vector<std::uint8_t> payload(std::max<std::size_t>(size - 1, 1),
                                    0);  // a buffer holds >= 1 byte
  if (size > 1) std::memcpy(payload.data(), data + 1, size - 1);

  json attributes = json::object(), draco_attributes = json::object();
  json accessors = json::array();
  for (std::size_t i = 0; i < layout.size(); ++i) {
    attributes[layout[i].name] = i;
    draco_attributes[layout[i].name] = i;
    accessors.push_back(
        {{"componentType", layout[i].component_type}, {"count", 1}, {"type", layout[i].type}});
  }
  accessors.push_back({{"componentType", index_type}, {"count", 3}, {"type", "SCALAR"}});
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"KHR_draco_mesh_compression"}},
      {"extensionsRequired", {"KHR_draco_mesh_compression"}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes", attributes},
            {"indices", layout.size()},
            {"extensions",
             {{"KHR_draco_mesh_compression",
               {{"bufferView", 0}, {"attributes", draco_attributes}}}}}}}}}}},
      {"accessors", accessors},
      {"bufferViews", {{{"buffer", 0}, {"byteLength", payload.size()}}}},
      {"buffers", {{{"byteLength", payload.size()}}}},
  };
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  const std::size_t bin = (payload.size() + 3) / 4 * 4;
  std::vector<std::uint8_t> glb;
  put_u32(glb, 0x46546C67);
  put_u32(glb, 2);
  put_u32(glb, std::uint32_t(12 + 8 + text.size() + 8 + bin));
  put_u32(glb, std::uint32_t(text.size()));
  put_u32(glb, 0x4E4F534A);
  glb.insert(glb.end(), text.begin(), text.end());
  put_u32(glb, std::uint32_t(bin));
  put_u32(glb, 0x004E4942);
  glb.insert(glb.end(), payload.begin(), payload.end());
  glb.resize(glb.size() + (bin - payload.size()), 0);
  return glb;
}

int draco_one(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::vector<std::uint8_t> glb = draco_glb(data, size);
  auto& ws = fuzz::Workspace::get();
  const auto file = ws.put("in.glb", glb);
  Scene scene;
  if (!fuzz::run_checked([&] { scene = read_gltf(file, fuzz::read_options()); })) return 0;
  fuzz::check_round_trip(scene, "out.glb");
  WriteOptions draco;
  draco.draco.enabled = true;
  fuzz::check_round_trip(scene, "out-draco.glb", draco);
  return 0;
}

}  // namespace curvify::fuzz

CURVIFY_FUZZ_ENTRY(draco_one)
