// curvify-view as a pipeline sees it: exit codes and one-line messages for bad input, images
// that OpenImageIO reads back, atomic writes, and the window under xvfb-run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "curvify/io.h"
#include "view_cli.h"

namespace curvify::testing {
namespace {

class ViewCli : public ViewCliTest {
 protected:
  // A hyperbolic sphere in front of the origin, with one camera at the origin.
  std::string curved_file() {
    Scene s = curved_scene(Geometry::hyperbolic, 1.0);
    const int sphere = add_node(s, add_sphere(s, 0.3, add_material(s, 0.8, 0.6, 0.2), 48, 24),
                                move(Geometry::hyperbolic, {0, 0, -1.2}));
    // The Euclidean fallback that the format ties to the matrix (R = 1): conversions in the
    // viewer (--window's geometry keys) start from it.
    s.document.nodes[std::size_t(sphere)].translation = {0, 0, -1.2};
    tinygltf::Camera cam;
    cam.type = "perspective";
    cam.name = "front";
    cam.perspective.yfov = 0.9;
    cam.perspective.znear = 0.05;
    s.document.cameras.push_back(cam);
    const int node = add_node(s, -1, Isometry{});
    s.document.nodes[std::size_t(node)].camera = 0;
    const fs::path file = dir_ / "sphere.glb";
    write_scene(s, file);
    return file.string();
  }

  // A plain Euclidean triangle.
  std::string euclidean_file() {
    Scene s;
    s.document.asset.version = "2.0";
    const float p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, p));
    s.document.meshes.emplace_back().primitives.push_back(prim);
    s.document.nodes.emplace_back().mesh = 0;
    s.document.scenes.emplace_back().nodes.push_back(0);
    const fs::path file = dir_ / "triangle.gltf";
    write_scene(s, file);
    return file.string();
  }
};

TEST_F(ViewCli, RendersACurvedFileToPng) {
  SKIP_WITHOUT_GL();
  const std::string in = curved_file();
  const fs::path out = dir_ / "out.png";
  const Result r = run_view(in + " -o " + out.string() + " --size 96x64 --samples 1");
  ASSERT_EQ(r.code, 0) << r.output;
  auto image = OIIO::ImageInput::open(out.string());
  ASSERT_TRUE(image) << OIIO::geterror();
  EXPECT_EQ(image->spec().width, 96);
  EXPECT_EQ(image->spec().height, 64);
  // The sphere is drawn: the centre differs from the background corner.
  std::vector<unsigned char> px(std::size_t(96 * 64 * image->spec().nchannels));
  ASSERT_TRUE(
      image->read_image(0, 0, 0, image->spec().nchannels, OIIO::TypeDesc::UINT8, px.data()));
  const int nc = image->spec().nchannels;
  EXPECT_NE(px[std::size_t((32 * 96 + 48) * nc)], px[0]);
  // Atomic: no temporary left beside the output.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 2) << "the input and the output only";
}

TEST_F(ViewCli, DepthAovIsAFloatZChannel) {
  SKIP_WITHOUT_GL();
  const std::string in = curved_file();
  const fs::path out = dir_ / "depth.exr";
  const Result r =
      run_view(in + " -o " + out.string() + " --size 65x65 --camera front --aov depth");
  ASSERT_EQ(r.code, 0) << r.output;
  auto image = OIIO::ImageInput::open(out.string());
  ASSERT_TRUE(image) << OIIO::geterror();
  const OIIO::ImageSpec& spec = image->spec();
  ASSERT_EQ(spec.nchannels, 5);
  EXPECT_EQ(spec.channelnames[4], "Z");
  std::vector<float> px(std::size_t(65 * 65 * 5));
  ASSERT_TRUE(image->read_image(0, 0, 0, 5, OIIO::TypeDesc::FLOAT, px.data()));
  EXPECT_NEAR(px[std::size_t((32 * 65 + 32) * 5 + 4)], 1.2 - 0.3, 2e-3);  // R = 1
  EXPECT_TRUE(std::isinf(px[4]));
}

TEST_F(ViewCli, NotCurvedWithoutGeometryIsAnInputError) {
  const Result r = run_view(euclidean_file() + " -o " + (dir_ / "x.png").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("not a curved-space file"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--geometry"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(ViewCli, MissingCameraIsAnInputError) {
  const Result r = run_view(curved_file() + " -o " + (dir_ / "x.png").string() + " --camera 5");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("no camera 5"), std::string::npos) << r.output;
  const Result named =
      run_view(curved_file() + " -o " + (dir_ / "x.png").string() + " --camera side");
  EXPECT_EQ(named.code, 3) << named.output;
  EXPECT_NE(named.output.find("no camera 'side'"), std::string::npos) << named.output;
}

TEST_F(ViewCli, UnwritableOutputIsAnOutputError) {
  const Result r = run_view(curved_file() + " -o " + (dir_ / "missing" / "x.png").string());
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}

TEST_F(ViewCli, NoOpenGlIsItsOwnError) {
  // GLVND with no EGL vendor: no display can be created.
  const Result r = run_view(curved_file() + " -o " + (dir_ / "x.png").string(),
                            "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  EXPECT_EQ(r.code, 5) << r.output;
  EXPECT_NE(r.output.find("no OpenGL 3.3"), std::string::npos) << r.output;
}

TEST_F(ViewCli, BadOptionsAreUsageErrors) {
  const std::string in = curved_file();
  for (const char* bad :
       {"--size 12", "--shading shiny", "--eye 1,2,3", "--aov depth", "--geometry flat",
        "--background 1,2", "--orbit", "--exposure 0", "--exposure bright"}) {
    const Result r = run_view(in + " -o " + (dir_ / "x.png").string() + " " + bad);
    EXPECT_EQ(r.code, 1) << bad << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
  }
}

TEST_F(ViewCli, OrbitWritesNumberedFrames) {
  SKIP_WITHOUT_GL();
  const Result r = run_view(curved_file() + " -o " + (dir_ / "f.png").string() +
                            " --size 48x48 --samples 1 --frames 3 --orbit");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"f_0000.png", "f_0001.png", "f_0002.png"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
}

// A converted file's camera renders in every geometry: the image through `--camera` shows the
// model, and matches the one through --eye/--target/--fov at the camera's place (the camera
// looks at the origin, whose geodesic from the eye is the image of the straight line, so both
// views are the same). R = 3 keeps the eye (3.3 units out) inside the injective radius; a second
// camera's znear of 5 units lies past the equator of the compact spaces and is capped there.
TEST_F(ViewCli, FileCamerasRenderInEveryGeometry) {
  SKIP_WITHOUT_GL();
  Scene s = plain_model(PlainModel::bracket);
  add_camera(s, {0.6, 1.2, 3.0}, {0, 0, 0}, 0.7, 0.1, 100);
  add_camera(s, {0.6, 1.2, 3.0}, {0, 0, 0}, 0.7, 5.0, 0);
  const fs::path in = dir_ / "bracket.gltf";
  write_scene(s, in);
  for (const char* g : {"euclidean", "hyperbolic", "elliptic", "spherical"}) {
    SCOPED_TRACE(g);
    const std::string common =
        in.string() + " --geometry " + g + " --radius 3 --size 64x64 --samples 1 ";
    const fs::path by_camera = dir_ / (std::string(g) + "-camera.png");
    const fs::path by_eye = dir_ / (std::string(g) + "-eye.png");
    Result r = run_view(common + "--camera 0 -o " + by_camera.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("draws nothing"), std::string::npos) << r.output;
    if (std::string(g) == "elliptic" || std::string(g) == "spherical") {
      r = run_view(common + "--camera 1 -o " + (dir_ / "far-near.png").string());
      ASSERT_EQ(r.code, 0) << r.output;
      EXPECT_EQ(r.output.find("draws nothing"), std::string::npos) << r.output;
    }
    r = run_view(common + "--eye 0.6,1.2,3 --target 0,0,0 --fov " +
                 std::to_string(0.7 * 180 / std::numbers::pi) + " --near 0.1 --far 100 -o " +
                 by_eye.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const std::vector<bool> a = silhouette(read_pixels(by_camera)),
                            b = silhouette(read_pixels(by_eye));
    ASSERT_EQ(a.size(), 64u * 64u);
    ASSERT_EQ(b.size(), a.size());
    int both = 0, either = 0;
    for (std::size_t i = 0; i < a.size(); ++i) both += a[i] && b[i], either += a[i] || b[i];
    EXPECT_GT(both, 64 * 64 / 20) << "the model fills part of the view";
    EXPECT_GT(double(both) / either, 0.95) << "the camera sees what its eye and target see";
  }
}

// A file camera whose far plane lies far beyond the radius (zfar 10000 at R = 2: 5000 curved
// units) draws in hyperbolic space; a camera looking away from everything warns that the frame
// draws nothing (exit 0: an empty view is not an error).
TEST_F(ViewCli, FarPlaneBeyondOverflowDrawsAndEmptyFramesWarn) {
  SKIP_WITHOUT_GL();
  Scene s = plain_model(PlainModel::box);
  add_camera(s, {0, 0.5, 3}, {0, 0, 0}, 0.8, 0.05, 10000);
  add_camera(s, {0, 0.5, 3}, {0, 0.5, 6}, 0.8, 0.05, 10000);  // looking away
  const fs::path in = dir_ / "box.gltf";
  write_scene(s, in);
  const std::string common =
      in.string() + " --geometry hyperbolic --radius 2 --size 48x48 --samples 1 ";
  Result r = run_view(common + "--camera 0 -o " + (dir_ / "far.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("draws nothing"), std::string::npos) << r.output;
  int covered = 0;
  for (bool b : silhouette(read_pixels(dir_ / "far.png"))) covered += b;
  EXPECT_GT(covered, 48 * 48 / 10);
  r = run_view(common + "--camera 1 -o " + (dir_ / "away.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("draws nothing"), std::string::npos) << r.output;
}

TEST_F(ViewCli, GeometryConvertsInProcessAndCompareMakesAGrid) {
  SKIP_WITHOUT_GL();
  const std::string in = euclidean_file();
  const Result converted = run_view(in + " --geometry hyperbolic --refine none -o " +
                                    (dir_ / "h.png").string() + " --size 40x30 --samples 1");
  ASSERT_EQ(converted.code, 0) << converted.output;
  const Result grid = run_view(in + " --compare euclidean,elliptic,hyperbolic --refine none -o " +
                               (dir_ / "grid.png").string() + " --size 40x30 --samples 1");
  ASSERT_EQ(grid.code, 0) << grid.output;
  auto image = OIIO::ImageInput::open((dir_ / "grid.png").string());
  ASSERT_TRUE(image) << OIIO::geterror();
  EXPECT_EQ(image->spec().width, 120);  // three 40x30 panels side by side
  EXPECT_EQ(image->spec().height, 30);
}

// --geometry on a curved file converts its Euclidean fallback again, at the file's radius unless
// --radius gives another: the same geometry at R = 1 redraws the file's picture; at R = 3 the
// sphere (0.3 units, 1.2 out) looks larger, sinh(0.1) / sinh(0.4) against sinh(0.3) / sinh(1.2).
TEST_F(ViewCli, GeometryOnACurvedFileConvertsItsFallbackAtItsRadius) {
  SKIP_WITHOUT_GL();
  const std::string common = curved_file() + " --camera front --size 64x64 --samples 1 ";
  auto covered = [&](const std::string& arguments, const std::string& name) {
    const fs::path out = dir_ / (name + ".png");
    const Result r = run_view(common + arguments + " -o " + out.string());
    EXPECT_EQ(r.code, 0) << r.output;
    int n = 0;
    for (bool b : silhouette(read_pixels(out))) n += b;
    return n;
  };
  const int as_stored = covered("", "stored");
  const int again = covered("--geometry hyperbolic --refine none", "again");
  const int wider = covered("--geometry hyperbolic --refine none --radius 3", "wider");
  EXPECT_GT(as_stored, 64 * 64 / 50);
  EXPECT_NEAR(again, as_stored, 0.03 * as_stored);
  EXPECT_GT(wider, 1.25 * as_stored);
}

TEST_F(ViewCli, FramesMakeAnAnimatedGif) {
  SKIP_WITHOUT_GL();
  const fs::path out = dir_ / "spin.gif";
  const Result r = run_view(curved_file() + " -o " + out.string() +
                            " --size 32x32 --samples 1 --frames 4 --orbit");
  ASSERT_EQ(r.code, 0) << r.output;
  auto image = OIIO::ImageInput::open(out.string());
  ASSERT_TRUE(image) << OIIO::geterror();
  int frames = 0;
  while (image->seek_subimage(frames, 0)) ++frames;
  EXPECT_EQ(frames, 4);
}

TEST_F(ViewCli, WindowRunsUnderXvfb) {
  SKIP_WITHOUT_GL();
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  const fs::path shot = dir_ / "shot.png";
  const Result r =
      run_view(curved_file() + " --window --exit-after 3 --size 64x64 -o " + shot.string(), kXvfb);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(shot));
}

// The window's controls, driven by --keys (one scripted key a frame, fixed time step): flying
// forward and back returns to the same picture, switching to Euclidean shows the sphere at its
// Euclidean angular size and switching back restores it, '+' flattens the space, 'p' writes a
// screenshot. Sizes are measured as the covered area of the unlit sphere on black.
class ViewWindow : public ViewCli {
 protected:
  void SetUp() override {
    ViewCli::SetUp();
    std::string why;
    if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3: " << why;
    if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
    file_ = curved_file();
  }
  // Runs the window with the key script and returns the covered pixels of the final frame.
  double coverage(const std::string& keys, int frames, const std::string& name) {
    const fs::path out = dir_ / (name + ".png");
    const Result r = run_view(
        file_ +
            " --window --camera front --size 96x96 --samples 1 --shading unlit --background 0,0,0" +
            (keys.empty() ? "" : " --keys '" + keys + "'") + " --exit-after " +
            std::to_string(frames) + " -o " + out.string(),
        kXvfb);
    EXPECT_EQ(r.code, 0) << r.output;
    auto in = OIIO::ImageInput::open(out.string());
    if (!in) {
      ADD_FAILURE() << "no image " << out << ": " << OIIO::geterror() << "\n" << r.output;
      return 0;
    }
    const int w = in->spec().width, h = in->spec().height, c = in->spec().nchannels;
    std::vector<float> px(std::size_t(w) * std::size_t(h) * std::size_t(c));
    in->read_image(0, 0, 0, c, OIIO::TypeDesc::FLOAT, px.data());
    double covered = 0;
    for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i)
      covered += px[i * std::size_t(c)] > 0.1f ? 1 : 0;
    if (covered == 0) ADD_FAILURE() << name << ": nothing drawn\n" << r.output;
    return covered;
  }
  std::string file_;
};

TEST_F(ViewWindow, FlyingForwardAndBackReturns) {
  const double base = coverage("", 2, "base");
  ASSERT_GT(base, 50);
  const double forward = coverage("w*15", 16, "forward");
  EXPECT_GT(forward, base * 1.2) << "flying forward should bring the sphere closer";
  const double back = coverage("w*15,s*15", 31, "back");
  EXPECT_NEAR(back, base, base * 0.02) << "forward then back by the same steps";
}

TEST_F(ViewWindow, GeometryAndRadiusKeys) {
  const double base = coverage("", 2, "base");
  ASSERT_GT(base, 50);
  // Radius 0.3 at distance 1.2: angular radius asin(0.3 / 1.2) in Euclidean space against
  // asin(sinh 0.3 / sinh 1.2) in hyperbolic space; on the image plane the radii go as the
  // tangents: about 1.57 times the area.
  const double euclidean = coverage("1", 3, "euclidean");
  const double ratio =
      std::tan(std::asin(0.25)) / std::tan(std::asin(std::sinh(0.3) / std::sinh(1.2)));
  EXPECT_NEAR(euclidean / base, ratio * ratio, 0.1);
  const double round_trip = coverage("1,4", 3, "round-trip");
  EXPECT_NEAR(round_trip, base, base * 0.05);
  // A larger radius makes the same source scene less curved: the sphere grows toward its
  // Euclidean size.
  const double flatter = coverage("+,+,+", 4, "flatter");
  EXPECT_GT(flatter, base * 1.05);
  EXPECT_LT(flatter, euclidean);
}

TEST_F(ViewWindow, ScreenshotKeyWritesTheOutput) {
  const fs::path shot = dir_ / "shot.png";
  const std::string run = file_ + " --window --size 64x64 -o " + shot.string();
  const std::string xvfb = kXvfb;
  Result r = run_view(run + " --keys '.,esc'", xvfb);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(shot)) << "nothing asked for a screenshot";
  r = run_view(run + " --keys '.,p,esc'", xvfb);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(shot)) << r.output;
  EXPECT_NE(r.output.find("curvify-view: screenshot written to"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << "an informational line: " << r.output;
}

TEST_F(ViewCli, KeysNeedTheWindowAndKnownKeys) {
  Result r = run_view("x.glb -o y.png --keys w");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--keys needs --window"), std::string::npos) << r.output;
  r = run_view("x.glb --window --keys 'w,zz'");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("unknown key 'zz'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace curvify::testing
