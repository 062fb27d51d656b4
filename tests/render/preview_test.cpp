// Default previews that read well: with default settings, plain white models built
// here and every bundled sample show their shading in every geometry (at most 5% of the
// silhouette clipped at 255, its luminance spanning at least 30% of the range); a --compare
// grid and a --frames sequence use one exposure; EXR stays linear and unscaled; a number given
// to --exposure overrides auto exposure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "curvify/io.h"
#include "view_cli.h"

namespace curvify::testing {
namespace {

// A grid cell's label is drawn in its top rows (font size max(12, h / 14), baseline at 1.5
// sizes): they are left out of comparisons.
constexpr int kLabelRows = 24;

// How a preview reads, over the fully covered pixels (alpha 255 over a transparent background)
// of a rectangle: the fraction clipped (all three channels at 255) and the span of their luma
// (0.2126 R + 0.7152 G + 0.0722 B of the 8-bit values) from the 5th to the 95th percentile, as a
// fraction of 255.
struct Look {
  int silhouette = 0;
  double clipped = 0, span = 0;
};

Look look_of(const Pixels& p, int x0, int y0, int x1, int y1) {
  Look look;
  std::vector<double> luma;
  int clipped = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* c = p.at(x, y);
      if (p.channels == 4 && c[3] < 255) continue;  // RGB: the PNG had no transparent pixel
      luma.push_back(0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]);
      clipped += c[0] == 255 && c[1] == 255 && c[2] == 255;
    }
  look.silhouette = int(luma.size());
  if (luma.empty()) return look;
  std::sort(luma.begin(), luma.end());
  const auto at = [&](double q) { return luma[std::size_t(q * double(luma.size() - 1))]; };
  look.clipped = double(clipped) / double(luma.size());
  look.span = (at(0.95) - at(0.05)) / 255;
  return look;
}

const char* const kGeometries[] = {"euclidean", "elliptic", "spherical", "hyperbolic"};

class Preview : public ViewCliTest {
 protected:
  void SetUp() override {
    ViewCliTest::SetUp();
    std::string why;
    if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3: " << why;
  }
  // Renders `arguments` with default settings otherwise (a transparent background, so that
  // alpha tells the silhouette) into NAME.png and reads it back.
  Pixels render(const std::string& arguments, const std::string& name) {
    const fs::path out = dir_ / (name + ".png");
    const Result r = run_view(arguments + " --background 0,0,0,0 -o " + out.string());
    EXPECT_EQ(r.code, 0) << name << ": " << r.output;
    return read_pixels(out);
  }
  // The default preview of `input` in every geometry reads well.
  void expect_previews_read_well(const std::string& input, const std::string& name) {
    for (const char* g : kGeometries) {
      const std::string what = name + " " + g;
      const Pixels p = render(input + " --geometry " + g + " --size 96x96 -q", name + "-" + g);
      ASSERT_EQ(p.width, 96) << what;
      const Look look = look_of(p, 0, 0, p.width, p.height);
      std::printf("%s: silhouette %d, clipped %.1f%%, span %.0f%%\n", what.c_str(), look.silhouette,
                  100 * look.clipped, 100 * look.span);
      EXPECT_GE(look.silhouette, 20) << what;
      EXPECT_LE(look.clipped, 0.05) << what;
      EXPECT_GE(look.span, 0.30) << what;
    }
  }
};

TEST_F(Preview, PlainWhiteModelsShowTheirShading) {
  for (PlainModel m : {PlainModel::box, PlainModel::sphere, PlainModel::bracket})
    for (bool material : {true, false}) {
      const std::string name =
          std::string(plain_model_name(m)) + (material ? "" : "-default-material");
      const fs::path in = dir_ / (name + ".gltf");
      write_scene(plain_model(m, material), in);
      expect_previews_read_well(in.string(), name);
    }
}

TEST_F(Preview, BundledSamplesShowTheirShading) {
  for (const char* sample : {"lattice", "lego", "museum", "space"}) {
    const fs::path in = fs::path(CURVIFY_SOURCE_DIR) / "samples" / (std::string(sample) + ".glb");
    ASSERT_TRUE(fs::exists(in)) << in;
    expect_previews_read_well(in.string(), sample);
  }
}

// A material that glows: base black and metallic (no reflection at all), emissive `glow`.
int add_glow(Scene& s, double glow) {
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorFactor = {0, 0, 0, 1};
  m.pbrMetallicRoughness.metallicFactor = 1;
  m.emissiveFactor = {1, 1, 1};
  m.extensions["KHR_materials_emissive_strength"] =
      tinygltf::Value(tinygltf::Value::Object{{"emissiveStrength", tinygltf::Value(glow)}});
  s.document.extensionsUsed.push_back("KHR_materials_emissive_strength");
  s.document.materials.push_back(m);
  return int(s.document.materials.size() - 1);
}

// A second node drawing mesh 0's geometry with another material, at `at`.
int add_copy(Scene& s, int material, const Vec3& at) {
  tinygltf::Mesh mesh = s.document.meshes[0];
  mesh.primitives[0].material = material;
  s.document.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = int(s.document.meshes.size() - 1);
  node.translation = {at.x, at.y, at.z};
  s.document.nodes.push_back(node);
  s.document.scenes[0].nodes.push_back(int(s.document.nodes.size() - 1));
  return int(s.document.nodes.size() - 1);
}

// One exposure for the grid, measured on its Euclidean cell: that cell is the same picture at
// any radius, and the same as the Euclidean preview alone; the hyperbolic cell changes.
TEST_F(Preview, CompareGridUsesOneExposure) {
  const fs::path in = dir_ / "box.gltf";
  write_scene(plain_model(PlainModel::box), in);
  const std::string common = in.string() + " --size 96x96 --samples 1 ";
  const Pixels near = render(common + "--compare euclidean,hyperbolic --radius 1", "grid-1");
  const Pixels far = render(common + "--compare euclidean,hyperbolic --radius 4", "grid-4");
  const Pixels alone = render(common + "--geometry euclidean --radius 1", "alone");
  ASSERT_EQ(near.width, 192);
  ASSERT_EQ(far.width, 192);
  ASSERT_EQ(alone.width, 96);
  int euclidean_differs = 0, alone_differs = 0, hyperbolic_differs = 0, covered = 0;
  for (int y = kLabelRows; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      for (int c = 0; c < 3; ++c) {
        euclidean_differs += near.at(x, y)[c] != far.at(x, y)[c];
        alone_differs += near.at(x, y)[c] != alone.at(x, y)[c];
        hyperbolic_differs += near.at(x + 96, y)[c] != far.at(x + 96, y)[c];
      }
      covered += near.at(x, y)[3] == 255;
    }
  EXPECT_GT(covered, 1000);
  EXPECT_EQ(euclidean_differs, 0);
  EXPECT_EQ(alone_differs, 0);
  EXPECT_GT(hyperbolic_differs, 1000) << "the radius changes the hyperbolic cell";

  // With a light of the file's own, 2.8 units from the box: at R = 1 it reaches the hyperbolic
  // box sinh^2(2.8) / 2.8^2 = 8.6 times weaker. Under the Euclidean cell's exposure that cell is
  // much darker; an exposure of its own would have brightened it to match.
  Scene lit = plain_model(PlainModel::box);
  tinygltf::Light light;
  light.type = "point";
  light.intensity = 20;
  lit.document.lights.push_back(light);
  tinygltf::Node lamp;
  lamp.translation = {0, 2, 2};
  lamp.extensions["KHR_lights_punctual"] =
      tinygltf::Value(tinygltf::Value::Object{{"light", tinygltf::Value(0)}});
  lit.document.nodes.push_back(lamp);
  lit.document.scenes[0].nodes.push_back(1);
  lit.document.extensionsUsed.push_back("KHR_lights_punctual");
  const fs::path lit_in = dir_ / "lit-box.gltf";
  write_scene(lit, lit_in);
  const Pixels grid = render(
      lit_in.string() + " --size 96x96 --samples 1 --compare euclidean,hyperbolic --radius 1",
      "lit-grid");
  ASSERT_EQ(grid.width, 192);
  auto mean_luma = [&](int x0) {
    double sum = 0;
    int n = 0;
    for (int y = kLabelRows; y < 96; ++y)
      for (int x = x0; x < x0 + 96; ++x)
        if (grid.at(x, y)[3] == 255) {
          sum += 0.2126 * grid.at(x, y)[0] + 0.7152 * grid.at(x, y)[1] + 0.0722 * grid.at(x, y)[2];
          ++n;
        }
    return n ? sum / n : 0.0;
  };
  EXPECT_LT(mean_luma(96), 0.6 * mean_luma(0));
}

// One exposure for a sequence: a white sphere and a glowing one that flies out of view. Measured
// frame by frame, the glow would darken the first frame; the white sphere stays the same colour.
TEST_F(Preview, FramesUseOneExposure) {
  Scene s = plain_model(PlainModel::sphere);
  const int glow = add_copy(s, add_glow(s, 6.0), {1.5, 0, 0});
  const float times[] = {0, 1};
  const float path[] = {1.5f, 0, 0, 60, 0, 0};
  tinygltf::AnimationSampler sampler;
  sampler.input = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, times));
  sampler.output = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, path));
  sampler.interpolation = "LINEAR";
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = glow;
  channel.target_path = "translation";
  tinygltf::Animation animation;
  animation.samplers.push_back(sampler);
  animation.channels.push_back(channel);
  s.document.animations.push_back(animation);
  const fs::path in = dir_ / "fly-away.gltf";
  write_scene(s, in);
  render(in.string() + " --geometry euclidean --size 96x96 --samples 1 --frames 4 --fps 3",
         "frame");
  const Pixels first = read_pixels(dir_ / "frame_0000.png"),
               last = read_pixels(dir_ / "frame_0003.png");
  ASSERT_EQ(first.width, 96);
  ASSERT_EQ(last.width, 96);
  int white = 0, same = 0, glowing = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      if (first.at(x, y)[3] == 255 && last.at(x, y)[3] == 0) ++glowing;  // gone by the last
      if (last.at(x, y)[3] < 255) continue;  // the white sphere alone, in the last frame
      ++white;
      same += std::equal(first.at(x, y), first.at(x, y) + 3, last.at(x, y));
    }
  EXPECT_GT(glowing, 200) << "the glowing sphere is in the first frame";
  EXPECT_GT(white, 500);
  EXPECT_GT(same, white * 9 / 10) << "the white sphere looks the same in the first and last frame";
}

// EXR holds the radiance: a glow of 3 reads 3 (a tone-mapped value would be at most 1), and
// --exposure does not scale it (with a warning). On PNG a number overrides auto exposure.
TEST_F(Preview, ExrStaysLinearAndExposureOverrides) {
  Scene s = plain_model(PlainModel::sphere, false);
  s.document.materials.clear();
  s.document.meshes[0].primitives[0].material = add_glow(s, 3.0);
  const fs::path in = dir_ / "glow.gltf";
  write_scene(s, in);
  const std::string common = in.string() + " --geometry euclidean --size 48x48 --samples 1 ";
  Result r = run_view(common + "-o " + (dir_ / "a.exr").string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run_view(common + "--exposure 4 -o " + (dir_ / "b.exr").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: --exposure does not apply"), std::string::npos) << r.output;
  auto read = [](const fs::path& f) {
    std::vector<float> px;
    auto image = OIIO::ImageInput::open(f.string());
    if (!image) return px;
    px.resize(std::size_t(image->spec().image_pixels()) * 4);
    image->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data());
    return px;
  };
  const std::vector<float> a = read(dir_ / "a.exr"), b = read(dir_ / "b.exr");
  ASSERT_EQ(a.size(), 48u * 48u * 4);
  EXPECT_EQ(a, b);
  EXPECT_NEAR(*std::max_element(a.begin(), a.end()), 3.0, 0.01);
  const Pixels automatic = render(common, "auto");
  const Pixels dim = render(common + "--exposure 0.05", "dim");
  ASSERT_EQ(dim.width, 48);
  EXPECT_LT(dim.at(24, 24)[0] + 40, automatic.at(24, 24)[0]);
}

}  // namespace
}  // namespace curvify::testing
