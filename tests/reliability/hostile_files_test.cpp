// Hostile files for the glTF reader and writer: URIs in every disguise, huge data URIs, names
// that are not UTF-8, files that are not regular files (hostile_gltf.h's fixture). Each gives one
// line naming the file and the place, or reads where the file is merely unusual.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <thread>

#include "hostile_gltf.h"

namespace curvify::reliability {
namespace {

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
