// Hostile and broken glTF/GLB files that tests/io/gltf_malformed_test.cpp does not already
// cover: each gives one line naming the file and the place (or reads, where the file is
// merely unusual), in bounded time and memory, under ASan/UBSan too.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <thread>

#include "hostile_gltf.h"

namespace curvify::reliability {
namespace {

// ---- GLB container ------------------------------------------------------------------------

TEST_F(HostileGltf, GlbTheFixtureReads) {
  write_bytes(dir_ / "ok.glb", make_glb(triangle_glb()));
  EXPECT_EQ(read_error(dir_ / "ok.glb"), "");
}

TEST_F(HostileGltf, GlbHeaderLengthFarBeyondTheFile) {
  auto glb = make_glb(triangle_glb());
  set_u32(glb, 8, 0xFFFFFFFF);
  EXPECT_CONTAINS(error_of_glb(glb), "GLB: header declares 4294967295 bytes but the file has");
}

TEST_F(HostileGltf, GlbJsonChunkLengthNearFourGiB) {
  auto glb = make_glb(triangle_glb());
  set_u32(glb, 12, 0xFFFFFFF0);  // 20 + length overflows 32 bits
  EXPECT_CONTAINS(error_of_glb(glb),
                  "GLB: JSON chunk of 4294967280 bytes runs past the end of the file");
}

TEST_F(HostileGltf, GlbBinChunkLengthOverflowing32Bits) {
  auto glb = make_glb(triangle_glb());
  const std::size_t json_length = glb[12] | glb[13] << 8;
  set_u32(glb, 20 + json_length, 0xFFFFFFF8);  // offset + 8 + length wraps in 32 bits
  EXPECT_CONTAINS(error_of_glb(glb), "GLB: chunk of 4294967288 bytes at offset");
}

TEST_F(HostileGltf, GlbChunkHeaderCutShort) {
  auto glb = make_glb(triangle_glb());
  const std::size_t json_length = glb[12] | glb[13] << 8;
  glb.resize(20 + json_length + 4);  // half a chunk header after the JSON
  set_u32(glb, 8, std::uint32_t(glb.size()));
  // The half header is ignored (no whole chunk), so the buffer has no BIN chunk.
  EXPECT_CONTAINS(error_of_glb(glb),
                  "buffers[0]: refers to the GLB's BIN chunk, but the file has none");
}

TEST_F(HostileGltf, GlbBufferLongerThanItsBinChunk) {
  auto parts = triangle_glb();
  json j = json::parse(parts.json);
  j["buffers"][0]["byteLength"] = 1u << 30;
  parts.json = j.dump();
  EXPECT_CONTAINS(
      error_of_glb(make_glb(parts)),
      "buffers[0]: byteLength 1073741824 is larger than the GLB's BIN chunk (80 bytes)");
}

TEST_F(HostileGltf, GlbBinChunkMuchLongerThanItsBufferReadsWithAWarning) {
  auto parts = triangle_glb();
  parts.bin.resize(4096, 0xAB);
  write_bytes(dir_ / "long.glb", make_glb(parts));
  std::vector<std::string> warnings;
  ReadOptions o;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  EXPECT_EQ(read_error(dir_ / "long.glb", o), "");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_CONTAINS(warnings[0], "BIN chunk is 4016 bytes longer than byteLength");
}

TEST_F(HostileGltf, GlbFirstChunkNotJsonAndUnknownChunksSkipped) {
  auto glb = make_glb(triangle_glb());
  set_u32(glb, 16, 0x004E4942);  // the JSON chunk labelled BIN
  EXPECT_CONTAINS(error_of_glb(glb), "GLB: the first chunk is not a JSON chunk");
  // An unknown chunk between JSON and BIN is skipped, as the spec says.
  auto parts = triangle_glb();
  auto with_extra = make_glb({parts.json, {}, false});
  put_u32(with_extra, 8);
  put_u32(with_extra, 0x12345678);
  put_u32(with_extra, 0xDEADBEEF);
  put_u32(with_extra, 0xDEADBEEF);
  put_u32(with_extra, std::uint32_t(parts.bin.size()));
  put_u32(with_extra, 0x004E4942);
  with_extra.insert(with_extra.end(), parts.bin.begin(), parts.bin.end());
  set_u32(with_extra, 8, std::uint32_t(with_extra.size()));
  write_bytes(dir_ / "extra.glb", with_extra);
  EXPECT_EQ(read_error(dir_ / "extra.glb"), "");
}

TEST_F(HostileGltf, GlbTooShortForItsHeader) {
  write_text(dir_ / "short.glb", "glTF\x02");
  EXPECT_CONTAINS(error_of_file(dir_ / "short.glb"), "GLB: file is 5 bytes, too short");
  write_text(dir_ / "short.glb", "glT");
  EXPECT_CONTAINS(error_of_file(dir_ / "short.glb"), "not a GLB file");
}

// ---- declared lengths and counts ----------------------------------------------------------

TEST_F(HostileGltf, BufferLengthFarBeyondItsData) {
  json j = triangle_gltf();
  j["buffers"][0]["byteLength"] = std::uint64_t(1) << 52;
  EXPECT_CONTAINS(error_of(j),
                  "buffers[0]: byteLength 4503599627370496 exceeds the limit of 4294967296");
  ReadOptions unlimited;
  unlimited.max_bytes = std::numeric_limits<std::uint64_t>::max();
  EXPECT_CONTAINS(error_of(j, "bad.gltf", unlimited),
                  "buffers[0]: uri holds 80 bytes but byteLength is 4503599627370496");
  j["buffers"][0]["byteLength"] = 1e300;  // not an integer a size can hold
  EXPECT_CONTAINS(error_of(j), "buffers[0].byteLength: 1e+300 is not a non-negative integer");
}

TEST_F(HostileGltf, ExternalBinShorterThanDeclared) {
  write_bytes(dir_ / "short.bin", {1, 2, 3, 4});
  json j = triangle_gltf();
  j["buffers"][0]["uri"] = "short.bin";
  EXPECT_CONTAINS(error_of(j), "buffers[0]: uri holds 4 bytes but byteLength is 80");
}

TEST_F(HostileGltf, BufferViewOffsetAndLengthNear2To53) {
  json j = triangle_gltf();
  j["bufferViews"][0]["byteOffset"] = 9007199254740991ull;
  j["bufferViews"][0]["byteLength"] =
      9007199254740991ull;  // offset + length overflows nothing, but is far out
  EXPECT_CONTAINS(error_of(j),
                  "bufferViews[0]: byteOffset 9007199254740991 + byteLength 9007199254740991 reads "
                  "past buffers[0] (80 bytes)");
}

TEST_F(HostileGltf, AccessorOffsetNear2To53) {
  json j = triangle_gltf();
  j["accessors"][0]["byteOffset"] = 9007199254740991ull;
  EXPECT_CONTAINS(error_of(j),
                  "accessors[0]: byteOffset 9007199254740991 + count 3 x stride 12 reads past "
                  "bufferViews[0] (36 bytes)");
}

TEST_F(HostileGltf, CountTimesStrideOverflowing32Bits) {
  // 357913942 x 12 = 4294967304, which is 8 in 32 bits: a 32-bit size check would pass it.
  json j = triangle_gltf();
  j["accessors"][0]["count"] = 357913942;
  EXPECT_CONTAINS(error_of(j),
                  "accessors[0]: count 357913942 x stride 12 reads past bufferViews[0] (36 bytes)");
  // With an explicit stride: 1073741825 x 4 = 2^32 + 4.
  j = triangle_gltf();
  j["bufferViews"][2]["byteStride"] = 4;
  j["accessors"][2] = {
      {"bufferView", 2}, {"componentType", 5125}, {"count", 1073741825}, {"type", "SCALAR"}};
  EXPECT_CONTAINS(error_of(j),
                  "accessors[2]: count 1073741825 x stride 4 reads past bufferViews[2] (6 bytes)");
}

TEST_F(HostileGltf, CountTimesStrideOverflowing64Bits) {
  // 2^53 MAT4 elements (2^59 bytes) fit 64 bits and are refused as reading past the view;
  // 73201365182551213 x 252 wraps past 2^64 to 52 bytes, which a wrapping check would pass.
  json j = triangle_gltf();
  j["accessors"][0]["type"] = "MAT4";
  j["accessors"][0]["count"] = std::uint64_t(1) << 53;
  EXPECT_CONTAINS(error_of(j),
                  "accessors[0]: count 9007199254740992 x stride 64 reads past bufferViews[0]");
  j = triangle_gltf();
  j["bufferViews"][0]["byteStride"] = 252;
  j["accessors"][0]["count"] = 73201365182551213ull;  // x 252 = 2^64 + 52: wraps to 52
  EXPECT_CONTAINS(
      error_of(j),
      "accessors[0]: count 73201365182551213 x stride 252 reads past bufferViews[0] (36 bytes)");
}

TEST_F(HostileGltf, SparseCountBeyondItsViews) {
  // An accessor of 2^31 - 1 elements without a buffer view (zeros) and a sparse part as long:
  // refused by the range check, before anything is allocated.
  json j = triangle_gltf();
  j["accessors"].push_back({{"componentType", 5126},
                            {"count", 2147483647},
                            {"type", "VEC3"},
                            {"sparse",
                             {{"count", 2147483647},
                              {"indices", {{"bufferView", 2}, {"componentType", 5125}}},
                              {"values", {{"bufferView", 0}}}}}});
  Stopwatch time;
  EXPECT_CONTAINS(error_of(j),
                  "accessors[3].sparse.indices: byteOffset 0 + count 2147483647 x 4 reads past "
                  "bufferViews[2] (6 bytes)");
  EXPECT_LT(time.seconds(), hang_bound(5));
}

TEST_F(HostileGltf, ZeroAccessorBeyondTheMemoryBudget) {
  // No buffer view: the accessor is count zeros, which a 300-byte file could make 24 GiB.
  json j = triangle_gltf();
  j["accessors"].push_back({{"componentType", 5126}, {"count", 2147483647}, {"type", "VEC3"}});
  EXPECT_CONTAINS(error_of(j),
                  "accessors[3]: decoded data would exceed the limit of 4294967296 bytes");
  j["accessors"][3]["count"] = 100000;
  ReadOptions small;
  small.max_bytes = 1 << 20;
  EXPECT_CONTAINS(error_of(j, "bad.gltf", small),
                  "accessors[3]: decoded data would exceed the limit of 1048576 bytes");
}

// ---- indices and values -------------------------------------------------------------------

TEST_F(HostileGltf, IndicesOutOfRangeInEveryWidth) {
  auto with_indices = [&](int component_type, std::vector<std::uint8_t> bytes) {
    auto buffer = triangle_buffer();
    buffer.resize(72);
    buffer.insert(buffer.end(), bytes.begin(), bytes.end());
    json j = triangle_gltf(buffer);
    j["bufferViews"][2]["byteLength"] = bytes.size();
    j["accessors"][2]["componentType"] = component_type;
    return j;
  };
  std::vector<std::uint8_t> u32;
  append<std::uint32_t>(u32, {0, 1, 0xFFFFFFFF});
  EXPECT_CONTAINS(error_of(with_indices(5125, u32)),
                  "meshes[0].primitives[0]: index 4294967295 (accessors[2], element 2) is not "
                  "below the vertex count 3");
  EXPECT_CONTAINS(error_of(with_indices(5121, {0, 1, 255, 0})),
                  "index 255 (accessors[2], element 2) is not below the vertex count 3");
  // A strip is checked before it is made a list.
  json strip = with_indices(5121, {0, 1, 2, 3});
  strip["accessors"][2]["count"] = 4;
  strip["meshes"][0]["primitives"][0]["mode"] = 5;
  EXPECT_CONTAINS(error_of(strip),
                  "index 3 (accessors[2], element 3) is not below the vertex count 3");
  // Float indices are not indices.
  json floats = triangle_gltf();
  floats["meshes"][0]["primitives"][0]["indices"] = 0;
  EXPECT_CONTAINS(
      error_of(floats),
      "meshes[0].primitives[0]: indices accessors[0] are not SCALAR UNSIGNED_BYTE, _SHORT or _INT");
}

TEST_F(HostileGltf, InfinitePositionsAndNanMorphTargets) {
  auto buffer = triangle_buffer();
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(buffer.data() + 12, &inf, 4);  // element 1, x
  EXPECT_CONTAINS(
      error_of(triangle_gltf(buffer)),
      "accessors[0]: POSITION of meshes[0].primitives[0]: element 1 is not finite (inf)");
  // A morph target's positions are positions too.
  buffer = triangle_buffer();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(buffer.data() + 36 + 20, &nan, 4);  // normals' element 1, z: used as a target
  json j = triangle_gltf(buffer);
  j["meshes"][0]["primitives"][0]["targets"] = json::array({{{"POSITION", 1}}});
  EXPECT_CONTAINS(
      error_of(j),
      "accessors[1]: targets[0].POSITION of meshes[0].primitives[0]: element 1 is not finite");
}

TEST_F(HostileGltf, ZeroLengthAndNanNormalsRead) {
  // Not positions: kept as read (the converter copes, see hostile_convert_test.cpp).
  const float zero[3] = {0, 0, 0};
  expect_reads(triangle_gltf(triangle_buffer(zero)));
  const float nan[3] = {std::numeric_limits<float>::quiet_NaN(), 0, 0};
  expect_reads(triangle_gltf(triangle_buffer(nan)));
}

// ---- node graphs and nesting --------------------------------------------------------------

json chain_of_nodes(std::size_t n) {
  json j = triangle_gltf();
  json nodes = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    json node = {{"translation", {0.001, 0, 0}}};
    if (i + 1 < n) node["children"] = {i + 1};
    nodes.push_back(std::move(node));
  }
  nodes[n - 1]["mesh"] = 0;
  j["nodes"] = std::move(nodes);
  return j;
}

TEST_F(HostileGltf, HundredThousandDeepNodeChainReadsAndWrites) {
  Stopwatch time;
  write_text(dir_ / "deep.gltf", chain_of_nodes(100000).dump());
  Scene scene;
  ASSERT_NO_THROW(scene = read_scene(dir_ / "deep.gltf"));
  EXPECT_EQ(scene.document.nodes.size(), 100000u);
  ASSERT_NO_THROW(write_scene(scene, dir_ / "deep.glb"));
  EXPECT_EQ(read_error(dir_ / "deep.glb"), "");
  EXPECT_LT(time.seconds(), hang_bound(60));
}

TEST_F(HostileGltf, HundredThousandNodeCycleGivesAShortMessage) {
  json j = chain_of_nodes(100000);
  j["nodes"][99999]["children"] = {0};  // closes the chain into a ring
  Stopwatch time;
  const std::string e = error_of(j);
  EXPECT_CONTAINS(e, "node hierarchy has a cycle (nodes[0] -> nodes[1] -> ");
  EXPECT_CONTAINS(e, "-> ... (100000 nodes))");
  EXPECT_LT(e.size(), 1000u);
  EXPECT_LT(time.seconds(), hang_bound(30));
}

TEST_F(HostileGltf, DeeplyNestedJsonIsRefusedNotAStackOverflow) {
  // 100,000 nested arrays in extras (200 KB): parsers, copies and writers that recurse
  // would run out of stack.
  const std::string nested = std::string(100000, '[') + std::string(100000, ']');
  std::string text = triangle_gltf().dump();
  text.insert(text.size() - 1, ",\"extras\":" + nested);
  write_text(dir_ / "nested.gltf", text);
  EXPECT_CONTAINS(error_of_file(dir_ / "nested.gltf"), "nested deeper than");
  // Deep but reasonable nesting reads and writes back.
  text = triangle_gltf().dump();
  text.insert(text.size() - 1,
              ",\"extras\":{\"a\":" + std::string(100, '[') + "1" + std::string(100, ']') + "}");
  write_text(dir_ / "fine.gltf", text);
  Scene scene;
  ASSERT_NO_THROW(scene = read_scene(dir_ / "fine.gltf"));
  ASSERT_NO_THROW(write_scene(scene, dir_ / "fine.glb"));
  EXPECT_EQ(read_error(dir_ / "fine.glb"), "");
}

}  // namespace
}  // namespace curvify::reliability
