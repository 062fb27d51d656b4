// Malformed and hostile inputs, written by the tests: each must give one clear line that
// names the file and the element, and none may crash (these also run under ASan/UBSan).
#include <cstring>
#include <limits>
#include <random>

#include "gltf_test_support.h"

namespace curvify::gltf_test {
namespace {

std::vector<std::uint8_t> triangle_buffer() {
  std::vector<std::uint8_t> b;
  append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  append<std::uint16_t>(b, {0, 1, 2, 0});
  return b;
}

// A valid one-triangle glTF with its buffer in a data URI.
json make_triangle() {
  json j = json::parse(R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
      {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}]
  })");
  const auto buffer = triangle_buffer();
  j["buffers"] = json::array({{{"byteLength", buffer.size()}, {"uri", data_uri(buffer)}}});
  return j;
}

class Malformed : public ::testing::Test {
 protected:
  // Writes `j` as NAME and returns the error reading it gives.
  std::string error_for(const json& j, const std::string& name = "bad.gltf",
                        const ReadOptions& options = {}) {
    const fs::path file = dir_ / name;
    write_text(file, j.dump());
    return checked_error(file, options);
  }
  std::string checked_error(const fs::path& file, const ReadOptions& options = {}) {
    const std::string e = read_error(file, options);
    EXPECT_FALSE(e.empty()) << file << " was read without an error";
    EXPECT_EQ(e.find('\n'), std::string::npos) << "not one line: " << e;
    EXPECT_EQ(e.rfind(file.string(), 0), 0u) << "does not start with the file name: " << e;
    return e;
  }
  fs::path write_json(const json& j, const std::string& name = "ok.gltf") {
    write_text(dir_ / name, j.dump());
    return dir_ / name;
  }
  std::vector<std::uint8_t> valid_glb() {
    write_text(dir_ / "ok.gltf", make_triangle().dump());
    write_scene(read_scene(dir_ / "ok.gltf"), dir_ / "ok.glb");
    return read_bytes(dir_ / "ok.glb");
  }
  TempDir dir_;
};

#define EXPECT_CONTAINS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST_F(Malformed, TheFixtureItselfIsValid) {
  write_text(dir_ / "ok.gltf", make_triangle().dump());
  const Scene s = read_scene(dir_ / "ok.gltf");
  EXPECT_EQ(s.data[1].to_indices(), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(read_scene(dir_ / "ok.gltf").data[0].bytes, s.data[0].bytes);
}

TEST_F(Malformed, EmptyFile) {
  write_text(dir_ / "empty.gltf", "");
  EXPECT_CONTAINS(checked_error(dir_ / "empty.gltf"), "file is empty");
  write_text(dir_ / "empty.glb", "");
  EXPECT_CONTAINS(checked_error(dir_ / "empty.glb"), "file is empty");
}

TEST_F(Malformed, DirectoryNamedLikeAFile) {
  fs::create_directories(dir_ / "x.gltf");
  EXPECT_CONTAINS(checked_error(dir_ / "x.gltf"), "is a directory");
}

TEST_F(Malformed, MissingFile) {
  EXPECT_CONTAINS(checked_error(dir_ / "nothing.glb"), "file not found");
}

TEST_F(Malformed, BadJson) {
  write_text(dir_ / "bad.gltf", R"({"asset": {"version": "2.0"}, "nodes": [)");
  EXPECT_CONTAINS(checked_error(dir_ / "bad.gltf"), "invalid JSON");
  write_text(dir_ / "array.gltf", "[1, 2]");
  EXPECT_CONTAINS(checked_error(dir_ / "array.gltf"), "JSON root is not an object");
}

TEST_F(Malformed, NotGltf2) {
  json j = make_triangle();
  j["asset"]["version"] = "1.0";
  EXPECT_CONTAINS(error_for(j), "asset.version: '1.0' is not glTF 2.x");
  j.erase("asset");
  EXPECT_CONTAINS(error_for(j), "asset");
}

TEST_F(Malformed, TruncatedGlb) {
  const auto glb = valid_glb();
  for (std::size_t cut : {std::size_t(7), std::size_t(16), glb.size() / 2, glb.size() - 4}) {
    std::vector<std::uint8_t> part(glb.begin(), glb.begin() + std::ptrdiff_t(cut));
    write_bytes(dir_ / "cut.glb", part);
    const std::string e = checked_error(dir_ / "cut.glb");
    EXPECT_CONTAINS(e, "GLB");
  }
  std::vector<std::uint8_t> part(glb.begin(), glb.begin() + std::ptrdiff_t(glb.size() / 2));
  write_bytes(dir_ / "half.glb", part);
  EXPECT_CONTAINS(checked_error(dir_ / "half.glb"),
                  "header declares " + std::to_string(glb.size()) + " bytes");
}

TEST_F(Malformed, GlbChunkLengthsPastTheFile) {
  auto glb = valid_glb();
  auto put = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) glb[at + std::size_t(k)] = std::uint8_t(v >> (8 * k));
  };
  auto json_chunk = glb;
  put(12, 0xFFFFFFF0u);
  write_bytes(dir_ / "json.glb", glb);
  EXPECT_CONTAINS(checked_error(dir_ / "json.glb"),
                  "JSON chunk of 4294967280 bytes runs past the end");
  glb = json_chunk;
  const std::uint32_t json_length = u32_at(glb, 12);
  put(20 + json_length, 0x7FFFFFFFu);  // the BIN chunk's length
  write_bytes(dir_ / "bin.glb", glb);
  EXPECT_CONTAINS(checked_error(dir_ / "bin.glb"), "runs past the end of the file");
  glb = json_chunk;
  put(4, 1);
  write_bytes(dir_ / "version.glb", glb);
  EXPECT_CONTAINS(checked_error(dir_ / "version.glb"), "container version 1 is not supported");
  write_text(dir_ / "text.glb", make_triangle().dump());
  EXPECT_CONTAINS(checked_error(dir_ / "text.glb"), "not a GLB file");
}

TEST_F(Malformed, AccessorPastItsBufferView) {
  json j = make_triangle();
  j["accessors"][0]["count"] = 4096;
  EXPECT_EQ(error_for(j),
            (dir_ / "bad.gltf").string() +
                ": accessors[0]: count 4096 x stride 12 reads past bufferViews[0] (36 bytes)");
  j = make_triangle();
  j["accessors"][0]["byteOffset"] = 4;
  EXPECT_CONTAINS(error_for(j),
                  "accessors[0]: byteOffset 4 + count 3 x stride 12 reads past bufferViews[0]");
}

TEST_F(Malformed, OverflowingCountTimesStride) {
  json j = make_triangle();
  j["bufferViews"][0]["byteStride"] = 252;
  j["accessors"][0]["count"] = std::uint64_t(1) << 53;  // 2^53 x 252 overflows 64 bits
  EXPECT_CONTAINS(error_for(j),
                  "accessors[0]: count 9007199254740992 x stride 252 reads past bufferViews[0]");
}

TEST_F(Malformed, BufferViewPastItsBuffer) {
  json j = make_triangle();
  j["bufferViews"][1]["byteLength"] = 100;
  EXPECT_CONTAINS(
      error_for(j),
      "bufferViews[1]: byteOffset 36 + byteLength 100 reads past buffers[0] (44 bytes)");
  j = make_triangle();
  j["bufferViews"][0]["byteStride"] = 6;
  EXPECT_CONTAINS(error_for(j), "bufferViews[0]: byteStride 6 is not a multiple of 4");
}

TEST_F(Malformed, BufferShorterThanDeclared) {
  json j = make_triangle();
  j["buffers"][0]["byteLength"] = 400;
  EXPECT_CONTAINS(error_for(j), "buffers[0]: uri holds 44 bytes but byteLength is 400");
  j = make_triangle();
  j["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@";
  EXPECT_CONTAINS(error_for(j), "buffers[0]: data URI has an invalid base64 character");
}

TEST_F(Malformed, IntegersThatAreNot) {
  json j = make_triangle();
  j["accessors"][0]["count"] = -3;
  EXPECT_CONTAINS(error_for(j), "accessors[0].count: -3 is not a non-negative integer");
  j = make_triangle();
  j["nodes"][0]["mesh"] = 0.5;
  EXPECT_CONTAINS(error_for(j), "nodes[0].mesh: 0.5 is not a non-negative integer");
  j = make_triangle();
  j["meshes"][0]["primitives"][0]["indices"] = 4294967297.0;  // would truncate to 1 as an int
  EXPECT_CONTAINS(error_for(j), "meshes[0].primitives[0].indices");
}

TEST_F(Malformed, ReferencesOutOfRange) {
  json j = make_triangle();
  j["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 7;
  EXPECT_CONTAINS(error_for(j),
                  "meshes[0].primitives[0]: attributes.NORMAL refers to accessors[7] but there are "
                  "2 accessors");
  j = make_triangle();
  j["accessors"][1]["bufferView"] = 5;
  EXPECT_CONTAINS(error_for(j), "accessors[1]: bufferView refers to bufferViews[5]");
  j = make_triangle();
  j["bufferViews"][0]["buffer"] = 3;
  EXPECT_CONTAINS(error_for(j), "bufferViews[0]: buffer refers to buffers[3]");
}

TEST_F(Malformed, IndexPastTheVertices) {
  auto buffer = triangle_buffer();
  buffer[36 + 4] = 9;  // third index 9 >= 3 vertices
  json j = make_triangle();
  j["buffers"][0]["uri"] = data_uri(buffer);
  EXPECT_CONTAINS(
      error_for(j),
      "meshes[0].primitives[0]: index 9 (accessors[1], element 2) is not below the vertex count 3");
}

TEST_F(Malformed, NanPositions) {
  auto buffer = triangle_buffer();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(buffer.data() + 16, &nan, 4);  // element 1, y
  json j = make_triangle();
  j["buffers"][0]["uri"] = data_uri(buffer);
  EXPECT_CONTAINS(error_for(j),
                  "accessors[0]: POSITION of meshes[0].primitives[0]: element 1 is not finite");
}

TEST_F(Malformed, CyclicNodes) {
  json j = make_triangle();
  j["nodes"] =
      json::parse(R"([{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}])");
  EXPECT_CONTAINS(error_for(j), "nodes[1]: node has two parents");
  j["nodes"] = json::parse(R"([{"mesh": 0}, {"children": [2]}, {"children": [1]}])");
  EXPECT_CONTAINS(error_for(j), "node hierarchy has a cycle");
  j["nodes"] = json::parse(R"([{"mesh": 0, "children": [0]}])");
  EXPECT_CONTAINS(error_for(j), "nodes[0]: node is its own child");
}

TEST_F(Malformed, SparseIndexPastTheCount) {
  auto buffer = triangle_buffer();
  append<std::uint8_t>(buffer, {5, 0, 0, 0});  // sparse index 5 of 3
  append<float>(buffer, {9, 9, 9});
  json j = make_triangle();
  j["buffers"][0] = {{"byteLength", buffer.size()}, {"uri", data_uri(buffer)}};
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 4}});
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 12}});
  j["accessors"][0]["sparse"] = json::parse(
      R"({"count": 1, "indices": {"bufferView": 2, "componentType": 5121}, "values": {"bufferView": 3}})");
  EXPECT_CONTAINS(error_for(j),
                  "accessors[0].sparse.indices: index 5 (entry 0) is not below count 3");
}

// glTF fixes the types of the attributes and matrices that are read component by component;
// a file that breaks them is refused with the element named, not read past an element's end.
TEST_F(Malformed, AttributesAndMatricesOfTheWrongType) {
  json j = make_triangle();
  j["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = 0;
  EXPECT_CONTAINS(error_for(j),
                  "meshes[0].primitives[0]: attribute TANGENT (accessors[0]) is VEC3, glTF "
                  "requires VEC4");
  j = make_triangle();
  j["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 0;
  EXPECT_CONTAINS(error_for(j), "attribute JOINTS_0 (accessors[0]) is VEC3, glTF requires VEC4");
  j = make_triangle();
  j["meshes"][0]["primitives"][0].erase("indices");  // accessors[1] as an attribute only
  j["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 1;
  EXPECT_CONTAINS(error_for(j), "attribute NORMAL (accessors[1]) is SCALAR, glTF requires VEC3");
  j = make_triangle();
  j["meshes"][0]["primitives"][0].erase("indices");
  j["meshes"][0]["primitives"][0]["targets"] = json::parse(R"([{"POSITION": 1}])");
  EXPECT_CONTAINS(error_for(j),
                  "attribute targets[0].POSITION (accessors[1]) is SCALAR, glTF requires VEC3");
  j = make_triangle();
  j["meshes"][0]["primitives"][0]["targets"] = json::parse(R"([{"TANGENT": 0}])");
  EXPECT_EQ(read_error(write_json(j)), "") << "a morph target's TANGENT delta is VEC3";
  // The fuzzers' finding (tests/reliability/inputs/convert/skin-inverse-bind-matrices-mat2.gltf)
  // was a MAT2 accessor read as sixteen numbers a joint.
  j = make_triangle();
  j["skins"] = json::parse(R"([{"joints": [0], "inverseBindMatrices": 0}])");
  EXPECT_CONTAINS(error_for(j),
                  "skins[0]: inverseBindMatrices (accessors[0]) is VEC3, glTF requires MAT4 float");
}

// Animation samplers: float times, the channel path's output type, one output (three for
// CUBICSPLINE; one per morph target for weights) per time.
TEST_F(Malformed, AnimationsOfTheWrongShape) {
  auto buffer = triangle_buffer();
  append<float>(buffer, {0, 0.5f, 1});
  json j = make_triangle();
  j["buffers"][0] = {{"byteLength", buffer.size()}, {"uri", data_uri(buffer)}};
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 12}});
  j["accessors"].push_back({{"bufferView", 2},
                            {"componentType", 5126},
                            {"count", 3},
                            {"type", "SCALAR"},
                            {"min", {0}},
                            {"max", {1}}});
  j["animations"] = json::parse(R"([{"samplers": [{"input": 2, "output": 0}],
      "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}])");
  EXPECT_EQ(read_error(write_json(j)), "") << "the valid translation channel";
  json bad = j;
  bad["animations"][0]["channels"][0]["target"]["path"] = "rotation";
  EXPECT_CONTAINS(error_for(bad),
                  "animations[0].channels[0] (rotation, samplers[0]): output accessors[0] is VEC3, "
                  "a rotation channel needs VEC4");
  bad = j;
  bad["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
  EXPECT_CONTAINS(error_for(bad), "output accessors[0] has 3 elements, expected 3 times x 3 = 9");
  bad = j;
  bad["animations"][0]["samplers"][0]["input"] = 1;
  EXPECT_CONTAINS(error_for(bad), "input accessors[1] is not SCALAR float (times in seconds)");
  bad = j;
  bad["animations"][0]["channels"][0]["target"]["path"] = "weights";
  EXPECT_CONTAINS(error_for(bad),
                  "(weights, samplers[0]): the target node has no mesh with morph targets");
  bad["meshes"][0]["primitives"][0]["targets"] = json::parse(R"([{"POSITION": 0}])");
  bad["animations"][0]["samplers"][0]["output"] = 2;  // 3 weights for 3 times, one target
  EXPECT_EQ(read_error(write_json(bad)), "") << "one morph target, one weight per time";
  bad["meshes"][0]["primitives"][0]["targets"] =
      json::parse(R"([{"POSITION": 0}, {"POSITION": 0}])");
  EXPECT_CONTAINS(error_for(bad), "has 3 elements, expected 3 times x 1 x 2 targets = 6");
}

TEST_F(Malformed, UrisOutsideTheAssetFolder) {
  fs::create_directories(dir_ / "asset");
  write_bytes(dir_ / "outside.bin", triangle_buffer());
  json j = make_triangle();
  j["buffers"][0]["uri"] = "../outside.bin";
  write_text(dir_ / "asset" / "up.gltf", j.dump());
  EXPECT_CONTAINS(checked_error(dir_ / "asset" / "up.gltf"),
                  "buffers[0]: uri '../outside.bin' leaves the asset's folder");
  ReadOptions allow;
  allow.allow_external_uris = true;
  EXPECT_EQ(read_error(dir_ / "asset" / "up.gltf", allow), "");

  j["buffers"][0]["uri"] = (dir_ / "outside.bin").string();
  write_text(dir_ / "asset" / "abs.gltf", j.dump());
  EXPECT_CONTAINS(checked_error(dir_ / "asset" / "abs.gltf"), "is an absolute path");
  EXPECT_EQ(read_error(dir_ / "asset" / "abs.gltf", allow), "");

  j["buffers"][0]["uri"] = "https://example.com/x.bin";
  write_text(dir_ / "asset" / "web.gltf", j.dump());
  EXPECT_CONTAINS(checked_error(dir_ / "asset" / "web.gltf"), "has scheme 'https:'");
  EXPECT_CONTAINS(checked_error(dir_ / "asset" / "web.gltf", allow), "has scheme 'https:'");

  j["buffers"][0]["uri"] = "file:///etc/passwd";
  write_text(dir_ / "asset" / "file.gltf", j.dump());
  EXPECT_CONTAINS(checked_error(dir_ / "asset" / "file.gltf"), "is a file: URI");

  fs::create_symlink(dir_ / "outside.bin", dir_ / "asset" / "link.bin");
  j["buffers"][0]["uri"] = "link.bin";
  write_text(dir_ / "asset" / "link.gltf", j.dump());
  EXPECT_CONTAINS(checked_error(dir_ / "asset" / "link.gltf"), "outside the asset's folder");

  j["buffers"][0]["uri"] = "sub/../missing.bin";  // stays inside, but is not there
  write_text(dir_ / "asset" / "missing.gltf", j.dump());
  EXPECT_CONTAINS(checked_error(dir_ / "asset" / "missing.gltf"),
                  "buffers[0]: uri 'sub/../missing.bin': file not found");

  j = make_triangle();
  j["images"] = json::parse(R"([{"uri": "../../secret.png"}])");
  EXPECT_CONTAINS(error_for(j), "images[0]: uri '../../secret.png' leaves the asset's folder");
}

TEST_F(Malformed, SizeLimit) {
  ReadOptions small;
  small.max_bytes = 100;
  write_text(dir_ / "ok.gltf", make_triangle().dump());
  EXPECT_CONTAINS(checked_error(dir_ / "ok.gltf", small), "more than the limit of 100");
  json j = make_triangle();
  j["buffers"][0]["byteLength"] = std::uint64_t(1) << 40;
  EXPECT_CONTAINS(error_for(j), "buffers[0]: byteLength 1099511627776 exceeds the limit");
}

TEST_F(Malformed, GarbageDraco) {
  json j = make_triangle();
  j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  j["accessors"][0].erase("bufferView");
  j["accessors"][1].erase("bufferView");
  j["meshes"][0]["primitives"][0]["extensions"] = json::parse(
      R"({"KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}})");
  EXPECT_CONTAINS(error_for(j), "meshes[0].primitives[0]: KHR_draco_mesh_compression");
  j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = 9;
  EXPECT_CONTAINS(error_for(j),
                  "KHR_draco_mesh_compression: bufferView is missing or out of range");
}

// EXT_meshopt_compression was refused when required until the reader decoded it
// (meshopt_views.cpp; tests/reliability/hostile_meshopt_test.cpp): now a file that requires it
// reads, and the written document no longer names it.
TEST_F(Malformed, RequiredMeshoptCompressionIsDecodedNotRefused) {
  json j = make_triangle();
  j["extensionsUsed"] = j["extensionsRequired"] = {"EXT_meshopt_compression"};
  write_text(dir_ / "required.gltf", j.dump());
  const Scene s = read_scene(dir_ / "required.gltf");
  EXPECT_TRUE(s.document.extensionsRequired.empty());
  EXPECT_TRUE(s.document.extensionsUsed.empty());
}

// Every prefix and many corrupted copies of a real GLB: each reads or fails with an Error.
TEST_F(Malformed, CutAndCorruptedGlbsNeverCrash) {
  const auto glb = valid_glb();
  int errors = 0;
  for (std::size_t cut = 0; cut < glb.size(); cut += 3) {
    write_bytes(dir_ / "cut.glb", {glb.begin(), glb.begin() + std::ptrdiff_t(cut)});
    errors += !read_error(dir_ / "cut.glb").empty();
  }
  EXPECT_EQ(errors, int((glb.size() + 2) / 3));  // no prefix is a whole file
  std::mt19937 random(42);
  for (int round = 0; round < 300; ++round) {
    auto bad = glb;
    for (int k = 0; k < 3; ++k) bad[random() % bad.size()] = std::uint8_t(random());
    write_bytes(dir_ / "bad.glb", bad);
    try {
      read_scene(dir_ / "bad.glb");
    } catch (const Error&) {
    }
  }
}

}  // namespace
}  // namespace curvify::gltf_test
