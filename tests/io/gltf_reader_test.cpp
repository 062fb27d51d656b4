// The glTF reader on tiny hand-made files whose decoded values are known exactly:
// interleaved and sparse accessors, strips and fans, dequantization, padded matrices,
// embedded and external images.
#include <cstring>

#include "gltf_test_support.h"

namespace curvify::gltf_test {
namespace {

std::vector<float> floats_of(const AccessorData& d) {
  std::vector<float> v(d.bytes.size() / 4);
  std::memcpy(v.data(), d.bytes.data(), d.bytes.size());
  return v;
}

// A glTF around one buffer (data URI) and the given bufferViews/accessors/meshes.
json document(const std::vector<std::uint8_t>& buffer, json views, json accessors, json meshes) {
  return {{"asset", {{"version", "2.0"}}},
          {"buffers", json::array({{{"byteLength", buffer.size()}, {"uri", data_uri(buffer)}}})},
          {"bufferViews", std::move(views)},
          {"accessors", std::move(accessors)},
          {"meshes", std::move(meshes)},
          {"nodes", json::parse(R"([{"mesh": 0}])")},
          {"scenes", json::parse(R"([{"nodes": [0]}])")}};
}

Scene read_json(const TempDir& dir, const json& j, std::vector<std::string>* warnings = nullptr) {
  write_text(dir / "t.gltf", j.dump());
  ReadOptions options;
  if (warnings) options.warn = [warnings](const std::string& w) { warnings->push_back(w); };
  return read_scene(dir / "t.gltf", options);
}

TEST(GltfReader, InterleavedAttributesArePacked) {
  std::vector<std::uint8_t> b;
  // 3 vertices of (position xyz, normal xyz), stride 24.
  append<float>(b, {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1});
  TempDir dir;
  const Scene s = read_json(
      dir,
      document(b, json::parse(R"([{"buffer": 0, "byteLength": 72, "byteStride": 24}])"),
               json::parse(R"([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                                    {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 3, "type": "VEC3"}])"),
               json::parse(R"([{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}])")));
  EXPECT_EQ(floats_of(s.data[0]), (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  EXPECT_EQ(floats_of(s.data[1]), (std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}));
  EXPECT_TRUE(s.document.buffers.empty());
  EXPECT_TRUE(s.document.bufferViews.empty());
  EXPECT_EQ(s.document.accessors[1].bufferView, -1);
  EXPECT_EQ(s.document.accessors[1].byteOffset, 0u);
}

TEST(GltfReader, SparseValuesReplaceTheBase) {
  std::vector<std::uint8_t> b;
  append<float>(b, {1, 2, 3, 4});    // base, 4 scalars
  append<std::uint16_t>(b, {1, 3});  // sparse indices
  append<float>(b, {20, 40});        // sparse values
  TempDir dir;
  json accessors = json::parse(R"([
      {"bufferView": 0, "componentType": 5126, "count": 4, "type": "SCALAR",
       "sparse": {"count": 2, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 2}}},
      {"componentType": 5126, "count": 4, "type": "SCALAR",
       "sparse": {"count": 1, "indices": {"bufferView": 1, "byteOffset": 2, "componentType": 5123},
                  "values": {"bufferView": 2, "byteOffset": 4}}}])");
  json j = document(
      b,
      json::parse(
          R"([{"buffer": 0, "byteLength": 16}, {"buffer": 0, "byteOffset": 16, "byteLength": 4},
                                       {"buffer": 0, "byteOffset": 20, "byteLength": 8}])"),
      accessors, json::parse(R"([{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}])"));
  j["meshes"][0]["primitives"][0]["attributes"] = {{"_A", 0}, {"_B", 1}};
  const Scene s = read_json(dir, j);
  EXPECT_EQ(floats_of(s.data[0]), (std::vector<float>{1, 20, 3, 40}));
  EXPECT_EQ(floats_of(s.data[1]), (std::vector<float>{0, 0, 0, 40}));  // no bufferView: zeros
  EXPECT_FALSE(s.document.accessors[0].sparse.isSparse);
}

TEST(GltfReader, StripsAndFansBecomeTriangleLists) {
  std::vector<std::uint8_t> b;
  append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0, 0});  // 5 vertices
  TempDir dir;
  json j = document(
      b, json::parse(R"([{"buffer": 0, "byteLength": 60}])"),
      json::parse(R"([{"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3"}])"),
      json::parse(R"([{"primitives": [{"attributes": {"POSITION": 0}, "mode": 5},
                                                    {"attributes": {"POSITION": 0}, "mode": 6},
                                                    {"attributes": {"POSITION": 0}, "mode": 1}]}])"));
  const Scene s = read_json(dir, j);
  const auto& p = s.document.meshes[0].primitives;
  ASSERT_EQ(p[0].mode, TINYGLTF_MODE_TRIANGLES);
  // Strip: (v_i, v_{i+1+i%2}, v_{i+2-i%2}).
  EXPECT_EQ(s.data[std::size_t(p[0].indices)].to_indices(),
            (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
  // Fan: (v_{i+1}, v_{i+2}, v_0).
  ASSERT_EQ(p[1].mode, TINYGLTF_MODE_TRIANGLES);
  EXPECT_EQ(s.data[std::size_t(p[1].indices)].to_indices(),
            (std::vector<std::uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
  EXPECT_EQ(p[2].mode, TINYGLTF_MODE_LINE);  // lines stay
  EXPECT_EQ(p[2].indices, -1);
}

TEST(GltfReader, QuantizedAttributesBecomeFloat) {
  std::vector<std::uint8_t> b;
  append<std::int16_t>(
      b, {0, 32767, -32767, 0, 100, 200, 300, 0});  // POSITION SHORT normalized, padded to 8
  append<std::uint8_t>(b, {0, 255, 51, 0});  // TEXCOORD_0 UNSIGNED_BYTE normalized (2 x VEC2)
  append<std::uint8_t>(b, {255, 0, 0, 255, 0, 255, 0, 255});  // COLOR_0 normalized RGBA8: stays
  TempDir dir;
  json j = document(
      b,
      json::parse(
          R"([{"buffer": 0, "byteLength": 16, "byteStride": 8}, {"buffer": 0, "byteOffset": 16, "byteLength": 4},
                                       {"buffer": 0, "byteOffset": 20, "byteLength": 8}])"),
      json::parse(
          R"([{"bufferView": 0, "componentType": 5122, "normalized": true, "count": 2, "type": "VEC3"},
                                    {"bufferView": 1, "componentType": 5121, "normalized": true, "count": 2, "type": "VEC2"},
                                    {"bufferView": 2, "componentType": 5121, "normalized": true, "count": 2, "type": "VEC4"}])"),
      json::parse(
          R"([{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "COLOR_0": 2}, "mode": 0}]}])"));
  j["extensionsUsed"] = {"KHR_mesh_quantization"};
  j["extensionsRequired"] = {"KHR_mesh_quantization"};
  const Scene s = read_json(dir, j);
  EXPECT_EQ(s.data[0].component_type, TINYGLTF_COMPONENT_TYPE_FLOAT);
  EXPECT_FALSE(s.data[0].normalized);
  const auto pos = floats_of(s.data[0]);
  EXPECT_EQ(pos[0], 0.0f);
  EXPECT_EQ(pos[1], 1.0f);
  EXPECT_EQ(pos[2], -1.0f);
  EXPECT_FLOAT_EQ(pos[3], 100.0f / 32767);
  EXPECT_EQ(floats_of(s.data[1]), (std::vector<float>{0, 1, 0.2f, 0}));
  EXPECT_EQ(s.data[2].component_type, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
  EXPECT_TRUE(s.data[2].normalized);
  EXPECT_TRUE(s.document.extensionsUsed.empty());
  EXPECT_TRUE(s.document.extensionsRequired.empty());
}

TEST(GltfReader, ByteMatricesLoseTheirColumnPadding) {
  // MAT2 of UNSIGNED_BYTE: each column padded to 4 bytes (8 bytes per element).
  std::vector<std::uint8_t> b = {1, 2, 0, 0, 3, 4, 0, 0, 5, 6, 0, 0, 7, 8, 0, 0};
  TempDir dir;
  json j = document(
      b, json::parse(R"([{"buffer": 0, "byteLength": 16}])"),
      json::parse(R"([{"bufferView": 0, "componentType": 5121, "count": 2, "type": "MAT2"}])"),
      json::parse(R"([])"));
  j.erase("meshes");
  j["nodes"] = json::array({json::object()});
  const Scene s = read_json(dir, j);
  EXPECT_EQ(s.data[0].bytes, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8}));
  write_scene(s, dir / "m.glb");
  EXPECT_EQ(read_scene(dir / "m.glb").data[0].bytes, s.data[0].bytes);
  EXPECT_EQ(json_of(dir / "m.glb")["bufferViews"][0]["byteLength"], 16);
}

TEST(GltfReader, ImagesKeepTheirBytesAndGetAMimeType) {
  const std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 1, 2, 3};
  const std::vector<std::uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xE0, 9, 9};
  TempDir dir;
  write_bytes(dir / "tex one.png", png);
  std::string embedded = data_uri(jpeg);
  embedded.replace(0, std::string("data:application/octet-stream").size(), "data:image/jpeg");
  json j = {{"asset", {{"version", "2.0"}}},
            {"images", {{{"uri", "tex%20one.png"}}, {{"uri", embedded}}, {{"uri", "gone.png"}}}},
            {"textures", {{{"source", 0}}, {{"source", 1}}}}};
  std::vector<std::string> warnings;
  const Scene s = read_json(dir, j, &warnings);
  ASSERT_EQ(s.document.images.size(), 3u);
  EXPECT_EQ(s.document.images[0].image, png);
  EXPECT_EQ(s.document.images[0].mimeType, "image/png");
  EXPECT_EQ(s.document.images[0].uri, "tex%20one.png");
  EXPECT_EQ(s.document.images[1].image, jpeg);
  EXPECT_EQ(s.document.images[1].mimeType, "image/jpeg");
  EXPECT_EQ(s.document.images[1].uri, "");
  EXPECT_TRUE(s.document.images[2].image.empty());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("images[2]: uri 'gone.png': file not found"), std::string::npos)
      << warnings[0];

  // .glb: images go into buffer views with their mimeType; .gltf: next to the file, named
  // after it (<stem>_<index>.<ext>, docs/io.md).
  write_scene(s, dir / "out.glb");
  const json g = json_of(dir / "out.glb");
  EXPECT_EQ(g["images"][0]["mimeType"], "image/png");
  EXPECT_TRUE(g["images"][0].contains("bufferView"));
  EXPECT_EQ(g["images"][2]["uri"], "gone.png");
  fs::create_directories(dir / "o");
  write_scene(s, dir / "o" / "out.gltf");
  const json t = json_of(dir / "o" / "out.gltf");
  EXPECT_EQ(t["images"][0]["uri"], "out_0.png");
  EXPECT_EQ(read_bytes(dir / "o" / "out_0.png"), png);
  EXPECT_EQ(t["images"][1]["uri"], "out_1.jpg");
  EXPECT_EQ(read_bytes(dir / "o" / "out_1.jpg"), jpeg);
  EXPECT_FALSE(fs::exists(dir / "o" / "tex one.png"));
  const Scene back = read_scene(dir / "o" / "out.gltf");
  EXPECT_EQ(back.document.images[0].image, png);
  EXPECT_EQ(back.document.images[1].image, jpeg);
}

}  // namespace
}  // namespace curvify::gltf_test
