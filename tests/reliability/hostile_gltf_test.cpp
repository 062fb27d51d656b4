// Hostile and broken glTF/GLB files that tests/io/gltf_malformed_test.cpp does not already
// cover: each gives one line naming the file and the place (or reads, where the file is
// merely unusual), in bounded time and memory, under ASan/UBSan too.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <thread>

#include "io_internal.h"
#include "reliability_support.h"

namespace curvify::reliability {
namespace {

struct GlbParts {
  std::string json;
  std::vector<std::uint8_t> bin;
  bool with_bin = true;
};

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  append<std::uint32_t>(out, {v});
}
void set_u32(std::vector<std::uint8_t>& out, std::size_t at, std::uint32_t v) {
  std::memcpy(out.data() + at, &v, 4);
}

std::vector<std::uint8_t> make_glb(GlbParts p) {
  while (p.json.size() % 4) p.json.push_back(' ');
  while (p.bin.size() % 4) p.bin.push_back(0);
  std::vector<std::uint8_t> out;
  put_u32(out, 0x46546C67);
  put_u32(out, 2);
  put_u32(out, 0);  // total, below
  put_u32(out, std::uint32_t(p.json.size()));
  put_u32(out, 0x4E4F534A);
  out.insert(out.end(), p.json.begin(), p.json.end());
  if (p.with_bin) {
    put_u32(out, std::uint32_t(p.bin.size()));
    put_u32(out, 0x004E4942);
    out.insert(out.end(), p.bin.begin(), p.bin.end());
  }
  set_u32(out, 8, std::uint32_t(out.size()));
  return out;
}

// The triangle as a GLB: the buffer is the BIN chunk.
GlbParts triangle_glb() {
  json j = triangle_gltf();
  const auto bin = triangle_buffer();
  j["buffers"] = json::array({{{"byteLength", bin.size()}}});
  return {j.dump(), bin};
}

class HostileGltf : public ::testing::Test {
 protected:
  std::string error_of(const json& j, const std::string& name = "bad.gltf",
                       const ReadOptions& o = {}) {
    write_text(dir_ / name, j.dump());
    return error_of_file(dir_ / name, o);
  }
  std::string error_of_glb(const std::vector<std::uint8_t>& glb, const ReadOptions& o = {}) {
    write_bytes(dir_ / "bad.glb", glb);
    return error_of_file(dir_ / "bad.glb", o);
  }
  std::string error_of_file(const fs::path& file, const ReadOptions& o = {}) {
    const std::string e = read_error(file, o);
    EXPECT_ONE_LINE_ERROR(e, file);
    return e;
  }
  void expect_reads(const json& j, const std::string& name = "ok.gltf") {
    write_text(dir_ / name, j.dump());
    EXPECT_EQ(read_error(dir_ / name), "");
  }
  TempDir dir_;
};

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

// ---- URIs ---------------------------------------------------------------------------------

TEST_F(HostileGltf, SelfReferencingUrisRead) {
  // The .gltf's own bytes as its buffer and as an image: odd, but inside the folder.
  json j = triangle_gltf();
  j["buffers"].push_back({{"byteLength", 4}, {"uri", "self.gltf"}});
  j["images"] = json::array({{{"uri", "self.gltf"}}});
  write_text(dir_ / "self.gltf", j.dump());
  std::vector<std::string> warnings;
  ReadOptions o;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  Scene scene;
  ASSERT_NO_THROW(scene = read_scene(dir_ / "self.gltf", o));
  ASSERT_EQ(scene.document.images.size(), 1u);
  EXPECT_EQ(scene.document.images[0].image, read_bytes(dir_ / "self.gltf"));
  // A .glb naming itself: the whole container as a buffer.
  write_bytes(dir_ / "self.glb", make_glb(triangle_glb()));
  auto parts = triangle_glb();
  json g = json::parse(parts.json);
  g["buffers"].push_back({{"byteLength", 12}, {"uri", "self.glb"}});
  parts.json = g.dump();
  write_bytes(dir_ / "self.glb", make_glb(parts));
  EXPECT_EQ(read_error(dir_ / "self.glb"), "");
}

TEST_F(HostileGltf, UrisNamingFoldersOrNothing) {
  fs::create_directories(dir_ / "sub");
  json j = triangle_gltf();
  for (const char* uri : {".", "sub", "sub/", "./"}) {
    j["buffers"][0]["uri"] = uri;
    EXPECT_CONTAINS(error_of(j), "is a directory") << uri;
  }
  j["buffers"][0]["uri"] = "";
  EXPECT_CONTAINS(error_of(j), "buffers[0]: empty uri");
  j = triangle_gltf();
  j["images"] = json::array({{{"uri", "sub"}}});
  EXPECT_CONTAINS(error_of(j), "images[0]: uri 'sub': is a directory");
}

TEST_F(HostileGltf, EscapingUrisInEveryDisguise) {
  fs::create_directories(dir_ / "asset");
  write_bytes(dir_ / "outside.bin", triangle_buffer());
  json j = triangle_gltf();
  for (const char* uri : {"%2E%2E/outside.bin", "%2e%2e%2foutside.bin", "..\\outside.bin",
                          "sub/../../outside.bin", "./../outside.bin"}) {
    j["buffers"][0]["uri"] = uri;
    write_text(dir_ / "asset" / "up.gltf", j.dump());
    EXPECT_CONTAINS(error_of_file(dir_ / "asset" / "up.gltf"), "leaves the asset's folder") << uri;
  }
  for (const char* uri :
       {"C:/outside.bin", "c:\\outside.bin", "//server/share/outside.bin", "/etc/passwd"}) {
    j["buffers"][0]["uri"] = uri;
    write_text(dir_ / "asset" / "abs.gltf", j.dump());
    EXPECT_CONTAINS(error_of_file(dir_ / "asset" / "abs.gltf"), "is an absolute path") << uri;
  }
  for (const char* uri :
       {"file:outside.bin", "FILE:///etc/passwd", "http://localhost/x.bin", "javascript:x"}) {
    j["buffers"][0]["uri"] = uri;
    write_text(dir_ / "asset" / "scheme.gltf", j.dump());
    error_of_file(dir_ / "asset" / "scheme.gltf");
  }
  j["buffers"][0]["uri"] = "x%00.bin";
  write_text(dir_ / "asset" / "nul.gltf", j.dump());
  EXPECT_CONTAINS(error_of_file(dir_ / "asset" / "nul.gltf"), "contains a NUL character");
  // A URI with a newline in it (legal in a JSON string) still gives one line.
  j["buffers"][0]["uri"] = "a\nb.bin";
  write_text(dir_ / "asset" / "newline.gltf", j.dump());
  EXPECT_CONTAINS(error_of_file(dir_ / "asset" / "newline.gltf"), "uri 'a\\x0ab.bin'");
}

TEST_F(HostileGltf, SymbolicLinkLoop) {
  fs::create_symlink("b.bin", dir_ / "a.bin");
  fs::create_symlink("a.bin", dir_ / "b.bin");
  json j = triangle_gltf();
  j["buffers"][0]["uri"] = "a.bin";
  EXPECT_CONTAINS(error_of(j), "buffers[0]: uri 'a.bin': cannot open");
}

TEST_F(HostileGltf, HugeDataUris) {
  // 8 MiB of buffer in one data URI (11 MB of base64): read in bounded time, and refused with
  // a clear line below the limit.
  std::vector<std::uint8_t> big = triangle_buffer();
  big.resize(std::size_t(8) << 20, 0x5A);
  json j = triangle_gltf(big);
  Stopwatch time;
  expect_reads(j, "big.gltf");
  EXPECT_LT(time.seconds(), hang_bound(60));
  ReadOptions small;
  small.max_bytes = 4 << 20;
  EXPECT_CONTAINS(error_of(j, "big.gltf", small), "more than the limit of 4194304");
  // External files that fit the limit one by one but not together.
  std::vector<std::uint8_t> part = triangle_buffer();
  part.resize(std::size_t(1) << 20, 1);
  j = triangle_gltf(part);
  j["buffers"][0]["uri"] = "part0.bin";
  write_bytes(dir_ / "part0.bin", part);
  for (int k = 1; k < 3; ++k) {
    write_bytes(dir_ / ("part" + std::to_string(k) + ".bin"), part);
    j["buffers"].push_back(
        {{"byteLength", part.size()}, {"uri", "part" + std::to_string(k) + ".bin"}});
  }
  ReadOptions two_and_a_half;
  two_and_a_half.max_bytes = std::uint64_t(5) << 19;
  EXPECT_CONTAINS(
      error_of(j, "parts.gltf", two_and_a_half),
      "buffers[2]: uri 'part2.bin': file is 1048576 bytes, more than the limit of 524288");
  expect_reads(j, "parts.gltf");
  // Malformed data URIs.
  j = triangle_gltf();
  j["buffers"][0]["uri"] = "data:application/octet-stream;base64";  // no comma
  EXPECT_CONTAINS(error_of(j), "buffers[0]: malformed data URI");
  j["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAA=AAA";  // data after padding
  EXPECT_CONTAINS(error_of(j), "buffers[0]: data URI has an invalid base64 character at offset 5");
}

// ---- names and files ----------------------------------------------------------------------

TEST_F(HostileGltf, NonUtf8JsonIsOneLine) {
  std::string text = triangle_gltf().dump();
  text.insert(text.size() - 1, ",\"extras\":{\"name\":\"caf\xE9\"}");
  write_text(dir_ / "latin1.gltf", text);
  EXPECT_CONTAINS(error_of_file(dir_ / "latin1.gltf"), "invalid JSON");
}

TEST_F(HostileGltf, NonUtf8FileNamesRead) {
  const fs::path file = dir_ / "caf\xE9.gltf";
  write_text(file, triangle_gltf().dump());
  Scene scene;
  ASSERT_NO_THROW(scene = read_scene(file));
  ASSERT_NO_THROW(write_scene(scene, dir_ / "caf\xE9-out.gltf"));
  EXPECT_EQ(read_error(dir_ / "caf\xE9-out.gltf"), "");
}

TEST_F(HostileGltf, WritingNamesThatAreNotUtf8GivesAnError) {
  // The readers never make such names (OBJ names are read as Latin-1), but a program may.
  write_text(dir_ / "ok.gltf", triangle_gltf().dump());
  Scene scene = read_scene(dir_ / "ok.gltf");
  scene.document.meshes[0].name = "caf\xE9";
  try {
    write_scene(scene, dir_ / "out.glb");
    ADD_FAILURE() << "written";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  (dir_ / "out.glb").string() + ": cannot write the document: ", 0),
              0u)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "out.glb"));
}

TEST_F(HostileGltf, IntegerAccessorsBeyondIntRangeWriteExactMinMax) {
  // tinygltf would write the min/max of UNSIGNED_INT data through an int cast (UB from 2^31).
  write_text(dir_ / "ok.gltf", triangle_gltf().dump());
  Scene scene = read_scene(dir_ / "ok.gltf");
  const std::uint32_t values[] = {7, 4000000000u};
  AccessorData d;
  d.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  d.type = TINYGLTF_TYPE_SCALAR;
  d.count = 2;
  d.bytes.resize(8);
  std::memcpy(d.bytes.data(), values, 8);
  scene.add_accessor(d, "big");
  write_scene(scene, dir_ / "big.gltf");
  const json out =
      json::parse(std::string(reinterpret_cast<const char*>(read_bytes(dir_ / "big.gltf").data()),
                              read_bytes(dir_ / "big.gltf").size()));
  EXPECT_EQ(out["accessors"][3]["min"], json::array({7}));
  EXPECT_EQ(out["accessors"][3]["max"], json::array({4000000000u}));
  EXPECT_EQ(read_error(dir_ / "big.gltf"), "");
}

TEST_F(HostileGltf, DracoEncoderGetsNonFiniteOrHugeAttributes) {
  // Found by the draco fuzzer: a decoded TANGENT with NaN and 1e38 values, written again with
  // Draco, crashed libdraco's entropy coder (max - min is not finite). Such attributes are
  // now written without Draco, with a warning.
  write_text(dir_ / "ok.gltf", triangle_gltf().dump());
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 3e38f}) {
    Scene scene = read_scene(dir_ / "ok.gltf");
    const float tangents[12] = {1, 0, 0, 1, -3e38f, 0, 0, 1, bad, 0, 0, 1};
    scene.document.meshes[0].primitives[0].attributes["TANGENT"] =
        scene.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, tangents));
    WriteOptions o;
    o.draco.enabled = true;
    std::vector<std::string> warnings;
    o.warn = [&](const std::string& w) { warnings.push_back(w); };
    ASSERT_NO_THROW(write_scene(scene, dir_ / "draco.glb", o)) << bad;
    ASSERT_EQ(warnings.size(), 1u) << bad;
    EXPECT_CONTAINS(warnings[0], "not Draco-compressed: attribute TANGENT");
    EXPECT_EQ(read_error(dir_ / "draco.glb"), "") << bad;
  }
}

TEST_F(HostileGltf, AnimationChannelsWithoutTargetOrNode) {
  // Found by the glb fuzzer (inputs/glb/animation-channel-without-target.glb): a channel
  // without its required target read, and was written with "node": -1 and "path": "", which
  // did not read back. A missing target or path is refused; a target without a node (the
  // spec allows one that an extension defines) is dropped with a warning, not silently.
  json j = triangle_gltf();
  j["accessors"].push_back(
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "SCALAR"}});
  j["animations"] = json::parse(R"([{"samplers": [{"input": 3, "output": 0}],
                                     "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}])");
  expect_reads(j);
  auto& channel = j["animations"][0]["channels"][0];
  channel = json::parse(R"({"sampler": 0})");
  EXPECT_CONTAINS(error_of(j), "animations[0].channels[0]: required property 'target' is missing");
  channel = json::parse(R"({"sampler": 0, "target": {"node": 0}})");
  EXPECT_CONTAINS(error_of(j),
                  "animations[0].channels[0].target: required property 'path' is missing");
  channel = json::parse(R"({"sampler": 0, "target": {"path": "translation"}})");
  write_text(dir_ / "nodeless.gltf", j.dump());
  std::vector<std::string> warnings;
  ReadOptions o;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  const Scene scene = read_scene(dir_ / "nodeless.gltf", o);
  ASSERT_FALSE(warnings.empty());
  EXPECT_CONTAINS(warnings[0], "animations[0].channels[0].target: no node");
  EXPECT_CONTAINS(warnings[0], "channel dropped");
  write_scene(scene, dir_ / "out.gltf");
  EXPECT_EQ(read_error(dir_ / "out.gltf"), "");
}

TEST_F(HostileGltf, EmptyAndWhitespaceFilesAndFoldersNamedLikeFiles) {
  write_text(dir_ / "space.gltf", "   \n\t ");
  EXPECT_CONTAINS(error_of_file(dir_ / "space.gltf"), "invalid JSON");
  write_text(dir_ / "nul.glb", std::string(64, '\0'));
  EXPECT_CONTAINS(error_of_file(dir_ / "nul.glb"), "not a GLB file");
  fs::create_directories(dir_ / "folder.glb");
  EXPECT_CONTAINS(error_of_file(dir_ / "folder.glb"), "is a directory");
  // Writing over a folder named like the output.
  write_text(dir_ / "ok.gltf", triangle_gltf().dump());
  const Scene scene = read_scene(dir_ / "ok.gltf");
  try {
    write_scene(scene, dir_ / "folder.glb");
    ADD_FAILURE() << "written over a folder";
  } catch (const Error& e) {
    EXPECT_CONTAINS(e.what(), "it is a directory");
  }
}

TEST_F(HostileGltf, NotARegularFile) {
  // A FIFO named .gltf must not block the reader (an open for reading waits for a writer).
  const fs::path fifo = dir_ / "pipe.gltf";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::atomic<bool> done{false};
  std::thread unblock([&] {  // if the reader blocks, let it go after 3 s so the test ends
    for (int k = 0; k < 30 && !done; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!done) {
      const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
    }
  });
  Stopwatch time;
  const std::string e = read_error(fifo);
  done = true;
  unblock.join();
  EXPECT_LT(time.seconds(), hang_bound(2)) << "the reader blocked on a FIFO";
  EXPECT_ONE_LINE_ERROR(e, fifo);
  EXPECT_CONTAINS(e, "is not a regular file");
  const fs::path obj_fifo = dir_ / "pipe.obj";
  ASSERT_EQ(::mkfifo(obj_fifo.c_str(), 0600), 0);
  EXPECT_CONTAINS(read_error(obj_fifo), "is not a regular file");
}

}  // namespace
}  // namespace curvify::reliability
