// The glTF writer on scenes built in memory: buffer layout, index types, min/max,
// determinism, atomic replacement, verbatim extras and extensions, Draco output.
#include <cmath>
#include <cstring>
#include <set>

#include "gltf_test_support.h"
#include "io_internal.h"

namespace curvify::gltf_test {
namespace {

// A grid of n x n vertices (POSITION, NORMAL, TEXCOORD_0, COLOR_0 as RGB8) in two triangles
// per cell, with the given index type.
Scene grid(int n, int index_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
  Scene s;
  std::vector<float> pos, nrm, uv;
  AccessorData color;
  color.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  color.type = TINYGLTF_TYPE_VEC3;
  color.normalized = true;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      pos.insert(pos.end(), {float(x), float(y), float((x * y) % 3)});
      nrm.insert(nrm.end(), {0, 0, 1});
      uv.insert(uv.end(), {float(x) / float(n - 1), float(y) / float(n - 1)});
      color.bytes.insert(color.bytes.end(), {std::uint8_t(x), std::uint8_t(y), 7});
    }
  color.count = std::size_t(n) * std::size_t(n);
  std::vector<std::uint32_t> idx;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const auto v = std::uint32_t(y * n + x);
      idx.insert(idx.end(), {v, v + 1, v + std::uint32_t(n), v + 1, v + std::uint32_t(n) + 1,
                             v + std::uint32_t(n)});
    }
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, pos));
  p.attributes["NORMAL"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, nrm));
  p.attributes["TEXCOORD_0"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC2, uv));
  p.attributes["COLOR_0"] = s.add_accessor(color);
  AccessorData indices = AccessorData::from_indices(idx);
  if (index_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    AccessorData shorts;
    shorts.component_type = index_type;
    shorts.type = TINYGLTF_TYPE_SCALAR;
    shorts.count = idx.size();
    shorts.bytes.resize(idx.size() * 2);
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const auto v = std::uint16_t(idx[i]);
      std::memcpy(shorts.bytes.data() + 2 * i, &v, 2);
    }
    indices = shorts;
  }
  p.indices = s.add_accessor(indices);
  tinygltf::Mesh mesh;
  mesh.name = "grid";
  mesh.primitives.push_back(p);
  s.document.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = "grid node";
  s.document.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  s.document.scenes.push_back(scene);
  s.document.defaultScene = 0;
  return s;
}

TEST(GltfWriter, LayoutIsAlignedAndTargeted) {
  TempDir dir;
  write_scene(grid(4), dir / "g.glb");
  const json j = json_of(dir / "g.glb");
  ASSERT_EQ(j["buffers"].size(), 1u);
  for (const auto& v : j["bufferViews"]) EXPECT_EQ(v.value("byteOffset", 0) % 4, 0) << v;
  const auto& acc = j["accessors"];
  const auto& views = j["bufferViews"];
  auto view_of = [&](int a) { return views[acc[a]["bufferView"].get<int>()]; };
  EXPECT_EQ(view_of(0)["target"], TINYGLTF_TARGET_ARRAY_BUFFER);
  EXPECT_EQ(view_of(4)["target"], TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  // RGB8 colours are 3 bytes: padded to a 4-byte stride.
  EXPECT_EQ(view_of(3)["byteStride"], 4);
  EXPECT_EQ(view_of(3)["byteLength"], 16 * 4);
  EXPECT_FALSE(view_of(0).contains("byteStride"));
  // POSITION min/max, exact.
  EXPECT_EQ(acc[0]["min"], json::parse("[0, 0, 0]"));
  EXPECT_EQ(acc[0]["max"], json::parse("[3, 3, 2]"));
  const Scene back = read_scene(dir / "g.glb");
  EXPECT_EQ(back.data[3].bytes, grid(4).data[3].bytes);  // padding removed again
}

TEST(GltfWriter, IndicesUseTheSmallestFriendlyType) {
  TempDir dir;
  write_scene(grid(4), dir / "small.glb");  // uint32 in, max 15: written as uint16
  EXPECT_EQ(json_of(dir / "small.glb")["accessors"][4]["componentType"],
            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  Scene bytes = grid(4);
  auto& d = bytes.data[4];
  const auto values = d.to_indices();
  d.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  d.bytes.assign(values.begin(), values.end());
  bytes.document.accessors[4].componentType = d.component_type;
  write_scene(bytes,
              dir / "bytes.glb");  // uint8 in: uint16 out (uint8 indices are poorly supported)
  EXPECT_EQ(json_of(dir / "bytes.glb")["accessors"][4]["componentType"],
            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  EXPECT_EQ(read_scene(dir / "bytes.glb").data[4].to_indices(), values);
  write_scene(grid(260), dir / "big.glb");  // 67600 vertices: uint32
  EXPECT_EQ(json_of(dir / "big.glb")["accessors"][4]["componentType"],
            TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  EXPECT_EQ(json_of(dir / "big.glb")["accessors"][4]["max"], json::array({67599}));
}

TEST(GltfWriter, OutputIsDeterministic) {
  TempDir dir;
  write_scene(grid(5), dir / "a.glb");
  write_scene(grid(5), dir / "b.glb");
  EXPECT_EQ(read_bytes(dir / "a.glb"), read_bytes(dir / "b.glb"));
  write_scene(read_scene(dir / "a.glb"), dir / "c.glb");
  EXPECT_EQ(read_bytes(dir / "a.glb"), read_bytes(dir / "c.glb"));
}

TEST(GltfWriter, WritesAreAtomicAndLeaveNoTemporaryFiles) {
  TempDir dir;
  write_text(dir / "g.glb", "old contents");
  write_scene(grid(3), dir / "g.glb");
  EXPECT_NO_THROW(read_scene(dir / "g.glb"));
  fs::create_directories(dir / "t");
  write_scene(grid(3), dir / "t" / "g.gltf");
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "t"))
    names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"g.bin", "g.gltf"}));
  EXPECT_THROW(write_scene(grid(3), dir / "missing-folder" / "g.glb"), Error);
  fs::create_directories(dir / "d.glb");
  EXPECT_THROW(write_scene(grid(3), dir / "d.glb"), Error);
  try {
    write_scene(grid(3), dir / "g.fbx");
    ADD_FAILURE() << "wrote an .fbx";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("use .glb or .gltf"), std::string::npos) << e.what();
  }
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  const std::vector<std::uint8_t> bytes = {1, 2, 3};
  write_file_atomically(dir / "raw.bin", bytes);
  EXPECT_EQ(read_bytes(dir / "raw.bin"), bytes);
}

TEST(GltfWriter, InconsistentScenesAreRefused) {
  Scene s = grid(3);
  s.document.nodes[0].mesh = 4;
  TempDir dir;
  EXPECT_THROW(write_scene(s, dir / "x.glb"), Error);
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
}

// Extras and unknown extensions the tinygltf::Value model cannot hold (null, empty
// objects, 64-bit integers) come out exactly as written, on every kind of object.
TEST(GltfWriter, UnknownExtensionsAndExtrasAreVerbatim) {
  const std::string odd =
      R"({"big": 123456789012345, "nothing": null, "empty": {}, "list": [1, 2.5, [], "x"]})";
  json j = json::parse(R"({
    "asset": {"version": "2.0", "extras": {"a": 1}, "minVersion": "2.0"},
    "extensionsUsed": ["VENDOR_thing"],
    "scenes": [{"nodes": [0]}], "nodes": [{"name": "n"}],
    "samplers": [{"name": "nearest", "magFilter": 9728}],
    "materials": [{"name": "m", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}]
  })");
  const json odd_json = json::parse(odd);
  j["extras"] = odd_json;
  j["extensions"] = {{"VENDOR_thing", odd_json}};
  j["nodes"][0]["extras"] = odd_json;
  j["nodes"][0]["extensions"] = {{"VENDOR_thing", odd_json}};
  j["samplers"][0]["extensions"] = {{"VENDOR_thing", odd_json}};
  j["materials"][0]["extensions"] = {{"VENDOR_thing", odd_json}};
  j["materials"][0]["pbrMetallicRoughness"]["extras"] = odd_json;
  TempDir dir;
  write_text(dir / "in.gltf", j.dump());
  Scene s = read_scene(dir / "in.gltf");
  write_scene(s, dir / "out.gltf");
  const json out = json_of(dir / "out.gltf");
  EXPECT_EQ(out["extras"].dump(), odd_json.dump());
  EXPECT_EQ(out["extensions"]["VENDOR_thing"].dump(), odd_json.dump());
  EXPECT_EQ(out["nodes"][0]["extras"].dump(), odd_json.dump());
  EXPECT_EQ(out["nodes"][0]["extensions"]["VENDOR_thing"].dump(), odd_json.dump());
  EXPECT_EQ(out["samplers"][0]["extensions"]["VENDOR_thing"].dump(), odd_json.dump());
  EXPECT_EQ(out["samplers"][0]["name"], "nearest");
  EXPECT_EQ(out["materials"][0]["extensions"]["VENDOR_thing"].dump(), odd_json.dump());
  EXPECT_EQ(out["materials"][0]["pbrMetallicRoughness"]["extras"].dump(), odd_json.dump());
  EXPECT_EQ(out["asset"]["minVersion"], "2.0");
  EXPECT_EQ(out["asset"]["extras"], json::parse(R"({"a": 1})"));

  // An extras value changed by code is written from the document instead.
  s.document.nodes[0].extras = tinygltf::Value(tinygltf::Value::Object{{"k", tinygltf::Value(3)}});
  s.document.nodes[0].extensions.erase("VENDOR_thing");
  write_scene(s, dir / "changed.gltf");
  const json changed = json_of(dir / "changed.gltf");
  EXPECT_EQ(changed["nodes"][0]["extras"], json::parse(R"({"k": 3})"));
  EXPECT_FALSE(changed["nodes"][0].contains("extensions"));
}

TEST(GltfWriter, DracoOutputDecodesWithinTheQuantizationError) {
  Scene s = grid(12);
  // A custom 4D attribute, as the converter writes.
  std::vector<float> p4;
  for (std::size_t i = 0; i < s.data[0].count; ++i)
    p4.insert(p4.end(), {float(i) * 0.01f, 1.0f, -2.0f, 0.5f});
  s.document.meshes[0].primitives[0].attributes["_POSITION4D"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, p4));
  TempDir dir;
  WriteOptions options;
  options.draco.enabled = true;
  options.draco.position_bits = 14;
  options.draco.generic_bits = 16;
  std::vector<std::string> warnings;
  options.warn = [&](const std::string& w) { warnings.push_back(w); };
  write_scene(s, dir / "d.glb", options);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  const json j = json_of(dir / "d.glb");
  EXPECT_EQ(j["extensionsRequired"], json::array({"KHR_draco_mesh_compression"}));
  const auto& prim = j["meshes"][0]["primitives"][0];
  ASSERT_TRUE(prim["extensions"].contains("KHR_draco_mesh_compression"));
  EXPECT_FALSE(j["accessors"][prim["attributes"]["POSITION"].get<int>()].contains("bufferView"));

  const Scene back = read_scene(dir / "d.glb");
  const auto& bp = back.document.meshes[0].primitives[0];
  const auto indices = back.data[std::size_t(bp.indices)].to_indices();
  const auto original = s.data[4].to_indices();
  ASSERT_EQ(indices.size(), original.size());
  const AccessorData& pos = back.data[std::size_t(bp.attributes.at("POSITION"))];
  const AccessorData& p4back = back.data[std::size_t(bp.attributes.at("_POSITION4D"))];
  // Each decoded vertex matches some original vertex within range / 2^bits.
  const double pos_tolerance = 11.0 / (1 << 14) + 1e-6, p4_tolerance = 1.21 / (1 << 16) + 1e-6;
  for (std::size_t v = 0; v < pos.count; ++v) {
    const int x = int(std::lround(pos.get(v, 0))), y = int(std::lround(pos.get(v, 1)));
    const std::size_t i = std::size_t(y * 12 + x);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(pos.get(v, c), s.data[0].get(i, c), pos_tolerance);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(p4back.get(v, c), s.data[5].get(i, c), p4_tolerance);
  }
  // The triangles are the same set of position triples.
  auto triangles = [](const std::vector<std::uint32_t>& idx, const AccessorData& p) {
    std::multiset<std::array<long, 9>> out;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      std::array<std::array<long, 3>, 3> corner;
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c)
          corner[std::size_t(k)][std::size_t(c)] =
              std::lround(p.get(idx[t + std::size_t(k)], c) * 100);
      std::rotate(corner.begin(), std::min_element(corner.begin(), corner.end()), corner.end());
      out.insert({corner[0][0], corner[0][1], corner[0][2], corner[1][0], corner[1][1],
                  corner[1][2], corner[2][0], corner[2][1], corner[2][2]});
    }
    return out;
  };
  EXPECT_TRUE(triangles(indices, pos) == triangles(original, s.data[0]));
  // Deterministic too.
  write_scene(s, dir / "e.glb", options);
  EXPECT_EQ(read_bytes(dir / "d.glb"), read_bytes(dir / "e.glb"));
}

// The default (kAutoBits) quantizes POSITION, NORMAL and custom attributes so finely that
// every decoded value is within DracoOptions::precision of its magnitude; texture coordinates
// keep 12 bits.
TEST(GltfWriter, AutoDracoBitsKeepTheRequestedPrecision) {
  Scene s = grid(12);
  std::vector<float> p4;
  for (std::size_t i = 0; i < s.data[0].count; ++i)
    p4.insert(p4.end(),
              {float(i) * 0.37f - 20.f, 1.0f + float(i % 7), -2.0f, 55.5f + float(i) * 0.01f});
  s.document.meshes[0].primitives[0].attributes["_POSITION4D"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, p4));
  TempDir dir;
  WriteOptions options;
  options.draco.enabled = true;
  write_scene(s, dir / "a.glb", options);
  const Scene back = read_scene(dir / "a.glb");
  const auto& bp = back.document.meshes[0].primitives[0];
  ASSERT_TRUE(back.document.extensionsRequired.empty() ||
              back.document.extensionsRequired[0] == "KHR_draco_mesh_compression");
  const AccessorData& pos = back.data[std::size_t(bp.attributes.at("POSITION"))];
  const AccessorData& p4back = back.data[std::size_t(bp.attributes.at("_POSITION4D"))];
  double pos_magnitude = 0, p4_magnitude = 0;
  for (std::size_t i = 0; i < s.data[0].count; ++i)
    for (int c = 0; c < 4; ++c) {
      if (c < 3) pos_magnitude = std::max(pos_magnitude, std::abs(s.data[0].get(i, c)));
      p4_magnitude = std::max(p4_magnitude, std::abs(s.data[5].get(i, c)));
    }
  double pos_error = 0, p4_error = 0;
  for (std::size_t v = 0; v < pos.count; ++v) {
    // The grid's vertex (x, y) is original vertex y * 12 + x.
    const std::size_t i = std::size_t(std::lround(pos.get(v, 1)) * 12 + std::lround(pos.get(v, 0)));
    for (int c = 0; c < 4; ++c) {
      if (c < 3) pos_error = std::max(pos_error, std::abs(pos.get(v, c) - s.data[0].get(i, c)));
      p4_error = std::max(p4_error, std::abs(p4back.get(v, c) - s.data[5].get(i, c)));
    }
  }
  const double precision = DracoOptions{}.precision;
  EXPECT_LE(pos_error, precision * pos_magnitude * 1.01);
  EXPECT_LE(p4_error, precision * p4_magnitude * 1.01);
  EXPECT_GT(p4_error, 0.0) << "quantized, not lossless";
}

TEST(GltfWriter, LosslessDracoKeepsFloatsExact) {
  Scene s = grid(6);
  TempDir dir;
  WriteOptions options;
  options.draco.enabled = true;
  options.draco.position_bits = 0;
  options.draco.normal_bits = 0;
  options.draco.texcoord_bits = 0;
  write_scene(s, dir / "l.glb", options);
  const Scene back = read_scene(dir / "l.glb");
  const auto& bp = back.document.meshes[0].primitives[0];
  const AccessorData& pos = back.data[std::size_t(bp.attributes.at("POSITION"))];
  std::set<std::array<float, 3>> a, b;
  for (std::size_t i = 0; i < pos.count; ++i)
    a.insert({float(pos.get(i, 0)), float(pos.get(i, 1)), float(pos.get(i, 2))});
  for (std::size_t i = 0; i < s.data[0].count; ++i)
    b.insert({float(s.data[0].get(i, 0)), float(s.data[0].get(i, 1)), float(s.data[0].get(i, 2))});
  EXPECT_EQ(a, b);
}

TEST(UriHelpers, ResolveInsideTheFolderOnly) {
  TempDir dir;
  EXPECT_EQ(io::resolve_uri("a%20b.bin", dir.path(), false, "w"), dir.path() / "a b.bin");
  EXPECT_EQ(io::resolve_uri("sub\\x.bin", dir.path(), false, "w"), dir.path() / "sub/x.bin");
  EXPECT_THROW(io::resolve_uri("a/../../x.bin", dir.path(), false, "w"), Error);
  EXPECT_THROW(io::resolve_uri("C:\\x.bin", dir.path(), false, "w"), Error);
  EXPECT_THROW(io::resolve_uri("", dir.path(), false, "w"), Error);
  EXPECT_EQ(io::encode_uri_file_name("a b#c.png"), "a%20b%23c.png");
  std::string mime;
  EXPECT_EQ(io::decode_data_uri("data:text/plain,hi%21", mime, "w"),
            (std::vector<std::uint8_t>{'h', 'i', '!'}));
  EXPECT_EQ(mime, "text/plain");
  EXPECT_EQ(io::decode_data_uri("data:;base64,AAEC", mime, "w"),
            (std::vector<std::uint8_t>{0, 1, 2}));
}

}  // namespace
}  // namespace curvify::gltf_test

namespace curvify::gltf_test {
namespace {

// A perspective camera without zfar is an infinite projection; tinygltf holds it as zfar 0,
// which glTF forbids in a file (zfar > znear): the writer must leave it out, and keep a real one.
TEST(GltfWriter, InfiniteCameraKeepsNoZfar) {
  TempDir dir;
  write_text(dir / "in.gltf", R"({"asset": {"version": "2.0"},
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}},
                {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 50}}],
    "nodes": [{"camera": 0}, {"camera": 1}], "scenes": [{"nodes": [0, 1]}], "scene": 0})");
  const Scene s = read_gltf(dir / "in.gltf");
  for (const char* name : {"out.gltf", "out.glb"}) {
    write_scene(s, dir / name);
    const json j = json_of(dir / name);
    EXPECT_FALSE(j["cameras"][0]["perspective"].contains("zfar"))
        << name << ": " << j["cameras"][0];
    EXPECT_EQ(j["cameras"][1]["perspective"]["zfar"], 50) << name;
    const Scene back = read_gltf(dir / name);
    EXPECT_TRUE(back.document.cameras == s.document.cameras) << name;
  }
}

}  // namespace
}  // namespace curvify::gltf_test
