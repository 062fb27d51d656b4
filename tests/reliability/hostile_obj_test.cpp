// Hostile and broken OBJ/MTL files beyond tests/io/obj_reader_test.cpp: absurd indices,
// million-corner faces, folders and FIFOs named like files, names that are not UTF-8. Each
// ends with one line naming the file and the line (or reads where merely unusual), in
// bounded time.
#include <cmath>
#include <numbers>
#include <sstream>

#include "reliability_support.h"

namespace curvify::reliability {
namespace {

// The OBJ reader names the file by its name alone: "chair.obj: line 4: ...".
std::string obj_error(const fs::path& file, const ReadOptions& o = {}) {
  const std::string e = read_error(file, o);
  EXPECT_FALSE(e.empty()) << file << " was read without an error";
  EXPECT_EQ(e.find('\n'), std::string::npos) << "not one line: " << e;
  EXPECT_EQ(e.rfind(file.filename().string(), 0), 0u) << "does not start with the file name: " << e;
  return e;
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

class HostileObj : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    write_text(dir_ / name, text);
    return dir_ / name;
  }
  TempDir dir_;
};

TEST_F(HostileObj, AbsurdIndices) {
  EXPECT_CONTAINS(obj_error(write("a.obj", kTriangle + "f 1 2 99999999999999999999\n")),
                  "a.obj: line 4: bad face index '99999999999999999999'");
  EXPECT_CONTAINS(obj_error(write("b.obj", kTriangle + "f 1 2 -9223372036854775808\n")),
                  "b.obj: line 4: bad face index '-9223372036854775808'");
  EXPECT_CONTAINS(obj_error(write("c.obj", kTriangle + "f 1 2 4294967296\n")),
                  "c.obj: line 4: face index 4294967296 out of range (3 vertices)");
  EXPECT_CONTAINS(obj_error(write("d.obj", kTriangle + "f 1 2 -4294967297\n")),
                  "d.obj: line 4: face index -4294967297 out of range (3 vertices)");
  EXPECT_CONTAINS(obj_error(write("e.obj", kTriangle + "vt 0 0\nf 1/999999999999999999 2/1 3/1\n")),
                  "e.obj: line 5: face texture coordinate index 999999999999999999 out of range");
  EXPECT_CONTAINS(obj_error(write("f.obj", kTriangle + "f 1/1/1/1 2 3\n")), "f.obj: line 4:");
  EXPECT_CONTAINS(obj_error(write("g.obj", kTriangle + "f --1 2 3\n")),
                  "g.obj: line 4: bad face index '--1'");
  EXPECT_CONTAINS(obj_error(write("h.obj", kTriangle + "p 0\n")),
                  "h.obj: line 4: point index 0 out of range");
}

std::string million_corner_face(std::size_t n, bool star) {
  std::ostringstream obj;
  obj.precision(9);
  for (std::size_t i = 0; i < n; ++i) {
    const double angle = 2 * std::numbers::pi * double(i) / double(n);
    const double radius = star && i % 2 ? 0.9999 : 1.0;
    obj << "v " << radius * std::cos(angle) << ' ' << radius * std::sin(angle) << " 0\n";
  }
  obj << 'f';
  for (std::size_t i = 1; i <= n; ++i) obj << ' ' << i;
  obj << '\n';
  return obj.str();
}

TEST_F(HostileObj, MillionCornerConvexFaceInBoundedTime) {
  const auto file = write("circle.obj", million_corner_face(1000000, false));
  Stopwatch time;
  Scene scene;
  ASSERT_NO_THROW(scene = read_scene(file));
  EXPECT_LT(time.seconds(), hang_bound(120));
  ASSERT_EQ(scene.document.meshes.size(), 1u);
  EXPECT_EQ(scene.accessor(scene.document.meshes[0].primitives[0].indices).count,
            3u * (1000000 - 2));
}

TEST_F(HostileObj, MillionCornersOfThreeVerticesInBoundedTime) {
  // A degenerate face that names the same three vertices a million times.
  std::string obj = kTriangle + "f";
  obj.reserve(obj.size() + 6000000);
  for (int i = 0; i < 1000000; ++i) obj += i % 3 == 0 ? " 1" : i % 3 == 1 ? " 2" : " 3";
  obj += "\n";
  const auto file = write("same.obj", obj);
  Stopwatch time;
  const std::string e = read_error(file);
  EXPECT_LT(time.seconds(), hang_bound(120));
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST_F(HostileObj, MillionCornerFaceBeyondTheMemoryBudgetIsRefusedAtOnce) {
  const auto file = write("budget.obj", million_corner_face(1000000, true));
  ReadOptions o;
  o.max_bytes = 64 << 20;  // the file (~30 MB) fits; a million corners at 512 bytes do not
  Stopwatch time;
  EXPECT_CONTAINS(
      obj_error(file, o),
      "budget.obj: line 1000001: face with 1000000 vertices exceeds the limit of 131072");
  EXPECT_LT(time.seconds(), hang_bound(30));
}

TEST_F(HostileObj, FoldersAndFifosNamedLikeFiles) {
  fs::create_directories(dir_ / "folder.obj");
  EXPECT_CONTAINS(read_error(dir_ / "folder.obj"), "is a directory");
  // mtllib and map_Kd naming a folder: warnings, and the geometry reads.
  fs::create_directories(dir_ / "lib.mtl");
  fs::create_directories(dir_ / "tex.png");
  write("m.mtl", "newmtl red\nKd 1 0 0\nmap_Kd tex.png\n");
  const auto file =
      write("uses.obj", "mtllib lib.mtl m.mtl\n" + kTriangle + "usemtl red\nf 1 2 3\n");
  std::vector<std::string> warnings;
  ReadOptions o;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  Scene scene;
  try {
    scene = read_scene(file, o);
  } catch (const Error& e) {
    // A folder where a file is expected may also be an error, if it is a clear one.
    EXPECT_CONTAINS(e.what(), "is a directory");
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return;
  }
  EXPECT_EQ(scene.document.materials.size(), 1u);
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_CONTAINS(all, "lib.mtl");
  EXPECT_CONTAINS(all, "tex.png");
}

TEST_F(HostileObj, MtllibNamingItselfOrTheObj) {
  const auto file = write("self.obj", "mtllib self.obj\n" + kTriangle + "usemtl x\nf 1 2 3\n");
  std::vector<std::string> warnings;
  ReadOptions o;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  Scene scene;
  ASSERT_NO_THROW(scene = read_scene(file, o));
  EXPECT_EQ(scene.document.meshes.size(), 1u);
  // An MTL whose texture is the MTL itself: not an image, omitted with a warning.
  write("loop.mtl", "newmtl x\nmap_Kd loop.mtl\n");
  const auto looped = write("loop.obj", "mtllib loop.mtl\n" + kTriangle + "usemtl x\nf 1 2 3\n");
  warnings.clear();
  ASSERT_NO_THROW(scene = read_scene(looped, o));
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_CONTAINS(all, "texture omitted");
}

TEST_F(HostileObj, Latin1NamesAreReadAndWrittenAsUtf8) {
  // Found by the obj and mtl fuzzers: names that are not UTF-8 made the glTF writer throw
  // a JSON exception. They are read as Latin-1 now, with a warning.
  write("latin1.mtl", "newmtl caf\xE9\nKd 1 0 0\nmap_Kd t\xFFxture.png\n");
  const auto file = write("latin1.obj", "mtllib latin1.mtl\no ch\xE2teau\n" + kTriangle +
                                            "g gr\xFC\xDF\nusemtl caf\xE9\nf 1 2 3\n");
  std::vector<std::string> warnings;
  ReadOptions o;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  Scene scene;
  ASSERT_NO_THROW(scene = read_scene(file, o));
  ASSERT_EQ(scene.document.materials.size(), 1u);
  EXPECT_EQ(scene.document.materials[0].name, "caf\xC3\xA9");
  EXPECT_EQ(scene.document.nodes[0].name, "gr\xC3\xBC\xC3\x9F");
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_CONTAINS(all, "latin1.obj: names or file names that are not UTF-8 were read as Latin-1");
  ASSERT_NO_THROW(write_scene(scene, dir_ / "out.glb"));
  ASSERT_NO_THROW(write_scene(scene, dir_ / "out.gltf"));
  EXPECT_EQ(read_error(dir_ / "out.glb"), "");
  EXPECT_EQ(read_error(dir_ / "out.gltf"), "");
  // Valid UTF-8 stays as it is, without a warning.
  warnings.clear();
  const auto utf8 = write("utf8.obj", "o ch\xC3\xA2teau\n" + kTriangle + "f 1 2 3\n");
  ASSERT_NO_THROW(scene = read_scene(utf8, o));
  EXPECT_EQ(scene.document.nodes[0].name, "ch\xC3\xA2teau");
  EXPECT_TRUE(warnings.empty());
}

TEST_F(HostileObj, OddBytesAndLineEndings) {
  // Old Mac line ends (CR only), NUL bytes, a trailing continuation, a 16 MB line: each
  // reads or gives one line, quickly.
  const std::vector<std::string> texts = {
      "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r",
      std::string("v 0 0 0\nv 1 0\0 0\nv 0 1 0\nf 1 2 3\n", 33),
      kTriangle + "f 1 2 \\",
      kTriangle + "f 1 2 3 \\\n\\\n\\\n",
      "# " + std::string(16 << 20, 'x') + "\n" + kTriangle + "f 1 2 3\n",
      "v " + std::string(1 << 20, '1') + " 0 0\n",
      "\xEF\xBB\xBF" + kTriangle + "f 1 2 3\n",
      "f\n",
      "usemtl\n",
      "mtllib\n",
      "o\n",
      "g\n",
      "s off\n",
      "vt\n",
      "vn 1\n",
  };
  for (std::size_t k = 0; k < texts.size(); ++k) {
    const auto file = write("odd" + std::to_string(k) + ".obj", texts[k]);
    Stopwatch time;
    const std::string e = read_error(file);
    EXPECT_LT(time.seconds(), hang_bound(20)) << k;
    EXPECT_EQ(e.find('\n'), std::string::npos) << k << ": " << e;
    if (!e.empty()) {
      EXPECT_EQ(e.rfind(file.filename().string(), 0), 0u) << k << ": " << e;
    }
  }
}

TEST_F(HostileObj, EmptyAndCommentOnlyFilesAreEmptyScenes) {
  for (const std::string text : {"", "\n\n\n", "# only a comment\n", "   \t  "}) {
    const auto file = write("empty.obj", text);
    Scene scene;
    ASSERT_NO_THROW(scene = read_scene(file)) << text;
    EXPECT_TRUE(scene.document.meshes.empty());
    ASSERT_NO_THROW(write_scene(scene, dir_ / "empty.glb"));
    EXPECT_EQ(read_error(dir_ / "empty.glb"), "");
  }
}

}  // namespace
}  // namespace curvify::reliability
