// Material textures beyond base colour, measured on a textured geodesic plane facing the
// camera: KHR_texture_transform (offset, rotation, scale, texCoord) against the spec's own
// example, normal maps (with and without TANGENT, handedness, scale) against the normal they
// must produce in camera space, and the metallic-roughness and occlusion textures against the
// factors they stand for (the same image with the value as a factor instead of a texture).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "png.h"
#include "test_scenes.h"

namespace curvify::testing {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSize = 129;
constexpr double kHalf = 0.3;      // the plane's half size, curved units
constexpr double kDistance = 1.0;  // from the eye, curved units

class MaterialTest : public ::testing::TestWithParam<Geometry> {
 protected:
  void SetUp() override {
    std::string why;
    if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  }
};

tinygltf::Value number_array(std::initializer_list<double> values) {
  tinygltf::Value::Array a;
  for (double v : values) a.push_back(tinygltf::Value(v));
  return tinygltf::Value(a);
}

// An image of w x h RGB pixels as a PNG texture, with a NEAREST/CLAMP sampler so that each
// texel's colour is exact. Returns the texture index.
int add_texture(Scene& s, int w, int h, const std::vector<std::uint8_t>& rgb) {
  tinygltf::Image image;
  image.mimeType = "image/png";
  image.image = samples::encode_png_rgb(w, h, rgb);
  s.document.images.push_back(image);
  tinygltf::Sampler sampler;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_NEAREST;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_NEAREST;
  sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
  s.document.samplers.push_back(sampler);
  tinygltf::Texture texture;
  texture.source = int(s.document.images.size() - 1);
  texture.sampler = int(s.document.samplers.size() - 1);
  s.document.textures.push_back(texture);
  return int(s.document.textures.size() - 1);
}

int add_constant_texture(Scene& s, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return add_texture(s, 1, 1, {r, g, b});
}

struct PlaneOptions {
  bool tangents = true;
  double handedness = 1;
  std::vector<double> uv1_offset;  // TEXCOORD_1 = TEXCOORD_0 + this, when given
};

// The geodesic plane z = 0 through the origin (half size kHalf, facing +z) as an n x n grid
// with TEXCOORD_0 running u = right, v = down (glTF's image orientation seen from the front),
// normals +z and tangents +x carried by parallel transport; placed kDistance in front of the
// camera. Returns the mesh index.
int add_textured_plane(Scene& s, int material, const PlaneOptions& o = {}) {
  const auto& root = s.document.extensions.at("CURVIFY_curved_space");
  const Geometry g = *parse_geometry(root.Get("geometry").Get<std::string>());
  const double R = root.Get("radius").GetNumberAsDouble();
  const int n = 8;
  std::vector<Vec3> positions, normals, tangents;
  std::vector<float> uv0, uv1;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double u = double(j) / n, v = double(i) / n;
      positions.push_back({-kHalf + 2 * kHalf * u, kHalf - 2 * kHalf * v, 0});
      normals.push_back({0, 0, 1});
      tangents.push_back({1, 0, 0});
      uv0.insert(uv0.end(), {float(u), float(v)});
      if (!o.uv1_offset.empty())
        uv1.insert(uv1.end(), {float(u + o.uv1_offset[0]), float(v + o.uv1_offset[1])});
    }
  std::vector<Vec4> p4(positions.size()), n4(positions.size()), t4(positions.size());
  port_points_and_normals(g, positions, normals, p4, n4);
  port_points_and_tangents(g, positions, tangents, p4, t4);
  std::vector<float> fp, f4, fn, ft4, ft;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (double c : {positions[i].x, positions[i].y, positions[i].z}) fp.push_back(float(c * R));
    for (double c : {p4[i].x, p4[i].y, p4[i].z, p4[i].w}) f4.push_back(float(c));
    for (double c : {n4[i].x, n4[i].y, n4[i].z, n4[i].w}) fn.push_back(float(c));
    for (double c : {t4[i].x, t4[i].y, t4[i].z, t4[i].w}) ft4.push_back(float(c));
    ft.insert(ft.end(), {1.0f, 0.0f, 0.0f, float(o.handedness)});
  }
  const std::vector<std::uint32_t> indices = grid_indices(n, n);  // counter-clockwise from +z
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = material;
  prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, fp));
  prim.attributes["_POSITION4D"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, f4));
  prim.attributes["NORMAL"] = s.add_accessor(
      AccessorData::from_floats(TINYGLTF_TYPE_VEC3, std::vector<float>(fp.size(), 0)));
  prim.attributes["_NORMAL4D"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, fn));
  if (o.tangents) {
    prim.attributes["TANGENT"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, ft));
    prim.attributes["_TANGENT4D"] =
        s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, ft4));
  }
  prim.attributes["TEXCOORD_0"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC2, uv0));
  if (!uv1.empty())
    prim.attributes["TEXCOORD_1"] =
        s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC2, uv1));
  prim.indices = s.add_accessor(AccessorData::from_indices(indices));
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  s.document.meshes.push_back(mesh);
  const int index = int(s.document.meshes.size() - 1);
  add_node(s, index, move(g, {0, 0, -kDistance}));
  return index;
}

View front_camera(Geometry g) {
  const bool compact = g == Geometry::elliptic || g == Geometry::spherical;
  return camera(Isometry{}, kPi / 3, 0.05, compact ? kPi - 0.05 : 20);
}

RenderSettings settings(Shading shading) {
  RenderSettings s;
  s.width = s.height = kSize;
  s.samples = 1;
  s.background = {0, 0, 0, 1};
  s.shading = shading;
  s.ambient = 0;
  return s;
}

Image render(const Scene& s, Shading shading, double ambient = 0) {
  const auto& root = s.document.extensions.at("CURVIFY_curved_space");
  const Geometry g = *parse_geometry(root.Get("geometry").Get<std::string>());
  Renderer renderer(s);
  RenderSettings rs = settings(shading);
  rs.ambient = ambient;
  return renderer.render(pose_scene(s), front_camera(g), rs);
}

// Pixels well inside the four quadrants of the plane as seen (the plane covers the middle
// ~60% of the image), and its centre.
constexpr int kLeft = kSize / 2 - 20, kRight = kSize / 2 + 20, kTop = kSize / 2 - 20,
              kBottom = kSize / 2 + 20, kMid = kSize / 2;

std::string rgb_at(const Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  auto channel = [](float c) { return c > 0.75f ? '1' : c < 0.25f ? '0' : '?'; };
  return {channel(p[0]), channel(p[1]), channel(p[2])};
}

// A 2 x 2 texture: red top left, green top right, blue bottom left, white bottom right.
int add_quadrant_material(Scene& s, const tinygltf::Value* transform, int tex_coord = 0) {
  const int texture = add_texture(s, 2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255});
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorTexture.index = texture;
  m.pbrMetallicRoughness.baseColorTexture.texCoord = tex_coord;
  if (transform)
    m.pbrMetallicRoughness.baseColorTexture.extensions["KHR_texture_transform"] = *transform;
  s.document.materials.push_back(m);
  return int(s.document.materials.size() - 1);
}

TEST_P(MaterialTest, TextureTransformFollowsTheSpec) {
  const Geometry g = GetParam();
  struct Case {
    const char* what;
    tinygltf::Value::Object transform;
    const char* top_left;  // expected colours of the plane's quadrants as seen
    const char* top_right;
    const char* bottom_left;
    const char* bottom_right;
  };
  const std::vector<Case> cases = {
      {"none", {}, "100", "010", "001", "111"},
      {"offset (0.5, 0) and scale 0.5: the top right quadrant",
       {{"offset", number_array({0.5, 0})}, {"scale", number_array({0.5, 0.5})}},
       "010",
       "010",
       "010",
       "010"},
      // The spec's example: "only the lower left quadrant of the source image, rotated
      // clockwise 90 degrees".
      {"offset (0, 1), rotation pi/2, scale 0.5: the lower left quadrant",
       {{"offset", number_array({0, 1})},
        {"rotation", tinygltf::Value(kPi / 2)},
        {"scale", number_array({0.5, 0.5})}},
       "001",
       "001",
       "001",
       "001"},
      // u' = v, v' = 1 - u: the image turned clockwise, so its top left corner appears at
      // the top right (the opposite direction would put white there).
      {"offset (0, 1), rotation pi/2",
       {{"offset", number_array({0, 1})}, {"rotation", tinygltf::Value(kPi / 2)}},
       "001",
       "100",
       "111",
       "010"},
  };
  for (const Case& c : cases) {
    Scene s = curved_scene(g, 2.0);
    const tinygltf::Value transform(c.transform);
    add_textured_plane(s, add_quadrant_material(s, c.transform.empty() ? nullptr : &transform));
    const Image image = render(s, Shading::unlit);
    EXPECT_EQ(rgb_at(image, kLeft, kTop), c.top_left) << c.what;
    EXPECT_EQ(rgb_at(image, kRight, kTop), c.top_right) << c.what;
    EXPECT_EQ(rgb_at(image, kLeft, kBottom), c.bottom_left) << c.what;
    EXPECT_EQ(rgb_at(image, kRight, kBottom), c.bottom_right) << c.what;
  }
}

TEST_P(MaterialTest, TextureTransformTexCoordOverridesTheSet) {
  const Geometry g = GetParam();
  // TEXCOORD_1 is TEXCOORD_0 shifted right by half the image: the whole plane then shows the
  // right half (green on top, white below) when the transform's texCoord picks set 1.
  Scene s = curved_scene(g, 2.0);
  const tinygltf::Value transform(tinygltf::Value::Object{{"texCoord", tinygltf::Value(1)}});
  PlaneOptions o;
  o.uv1_offset = {0.5, 0};
  add_textured_plane(s, add_quadrant_material(s, &transform, 0), o);
  const Image image = render(s, Shading::unlit);
  EXPECT_EQ(rgb_at(image, kLeft, kTop), "010");
  EXPECT_EQ(rgb_at(image, kLeft, kBottom), "111");
  // Control: the same plane without the override samples set 0 (red on top, blue below).
  Scene plain = curved_scene(g, 2.0);
  add_textured_plane(plain, add_quadrant_material(plain, nullptr, 0), o);
  const Image control = render(plain, Shading::unlit);
  EXPECT_EQ(rgb_at(control, kLeft, kTop), "100");
  EXPECT_EQ(rgb_at(control, kLeft, kBottom), "001");
}

// The normal shading writes n * 0.5 + 0.5 of the camera-space normal. The plane faces the eye,
// its tangent is +x and cross(n, t) is +y, in every geometry at the image centre.
std::array<double, 3> shown_normal(const Image& image) {
  const float* p = image.pixel(kMid, kMid);
  return {2.0 * p[0] - 1, 2.0 * p[1] - 1, 2.0 * p[2] - 1};
}

int add_normal_mapped_material(Scene& s, double x, double y, double z, double scale = 1) {
  const double len = std::sqrt(x * x + y * y + z * z);
  auto encode = [&](double c) { return std::uint8_t(std::lround((c / len * 0.5 + 0.5) * 255)); };
  tinygltf::Material m;
  m.normalTexture.index = add_constant_texture(s, encode(x), encode(y), encode(z));
  m.normalTexture.scale = scale;
  s.document.materials.push_back(m);
  return int(s.document.materials.size() - 1);
}

// `expected` in the tangent frame (t, b, n) = (+x, +y, the plane's normal). The shading shows
// the xyz part of the 4D normal: at the plane's centre, distance d = kDistance in front of the
// eye, that normal is (0, 0, cos d, sin d) (elliptic, spherical), (0, 0, cosh d, -sinh d)
// (hyperbolic), (0, 0, 1, 0) (Euclidean), while t and b stay (1,0,0,0) and (0,1,0,0).
void expect_normal(Geometry g, const Image& image, std::array<double, 3> expected,
                   const std::string& what) {
  const double len =
      std::sqrt(expected[0] * expected[0] + expected[1] * expected[1] + expected[2] * expected[2]);
  const double nz = g == Geometry::hyperbolic  ? std::cosh(kDistance)
                    : g == Geometry::euclidean ? 1.0
                                               : std::cos(kDistance);
  const std::array<double, 3> xyz = {expected[0] / len, expected[1] / len, expected[2] / len * nz};
  const auto got = shown_normal(image);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(got[std::size_t(c)], xyz[std::size_t(c)], 0.02) << what << " component " << c;
}

TEST_P(MaterialTest, NormalMapTiltsTheNormalInTheTangentFrame) {
  const Geometry g = GetParam();
  {
    Scene s = curved_scene(g, 2.0);
    add_textured_plane(s, add_normal_mapped_material(s, 0.6, 0, 0.8));
    expect_normal(g, render(s, Shading::normals), {0.6, 0, 0.8}, "toward the tangent");
  }
  {
    Scene s = curved_scene(g, 2.0);
    add_textured_plane(s, add_normal_mapped_material(s, 0, 0.6, 0.8));
    expect_normal(g, render(s, Shading::normals), {0, 0.6, 0.8}, "toward the bitangent");
  }
  {
    Scene s = curved_scene(g, 2.0);
    PlaneOptions o;
    o.handedness = -1;
    add_textured_plane(s, add_normal_mapped_material(s, 0, 0.6, 0.8), o);
    expect_normal(g, render(s, Shading::normals), {0, -0.6, 0.8}, "handedness -1");
  }
  {
    Scene s = curved_scene(g, 2.0);
    add_textured_plane(s, add_normal_mapped_material(s, 0.6, 0, 0.8, 0.5));
    expect_normal(g, render(s, Shading::normals), {0.3, 0, 0.8}, "scale 0.5");
  }
  {
    // Without TANGENT the frame comes from the texture coordinates: u runs along +x.
    Scene s = curved_scene(g, 2.0);
    PlaneOptions o;
    o.tangents = false;
    add_textured_plane(s, add_normal_mapped_material(s, 0.6, 0, 0.8), o);
    expect_normal(g, render(s, Shading::normals), {0.6, 0, 0.8}, "no TANGENT");
  }
  {
    // Control: the flat normal map changes nothing.
    Scene s = curved_scene(g, 2.0);
    add_textured_plane(s, add_normal_mapped_material(s, 0, 0, 1));
    expect_normal(g, render(s, Shading::normals), {0, 0, 1}, "flat map");
  }
}

double max_difference(const Image& a, const Image& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    worst = std::max(worst, double(std::abs(a.rgba[i] - b.rgba[i])));
  return worst;
}

// A lit plane (a point light between it and the eye, off the axis so the specular lobe shows)
// with the given material.
Scene lit_plane(Geometry g, const tinygltf::Material& m) {
  Scene s = curved_scene(g, 2.0);
  s.document.materials.push_back(m);
  add_textured_plane(s, 0);
  add_point_light(s, move(g, {0.1, 0.05, -0.6}), 1.0);
  return s;
}

TEST_P(MaterialTest, MetallicRoughnessTextureScalesTheFactors) {
  const Geometry g = GetParam();
  for (const auto& [roughness, metallic] :
       std::vector<std::pair<int, int>>{{128, 0}, {64, 255}, {200, 100}}) {
    tinygltf::Material textured;
    textured.pbrMetallicRoughness.baseColorFactor = {0.8, 0.5, 0.3, 1};
    textured.pbrMetallicRoughness.metallicFactor = 1;
    textured.pbrMetallicRoughness.roughnessFactor = 1;
    Scene a = lit_plane(g, textured);
    a.document.materials[0].pbrMetallicRoughness.metallicRoughnessTexture.index =
        add_constant_texture(a, 0, std::uint8_t(roughness), std::uint8_t(metallic));
    tinygltf::Material factors = textured;
    factors.pbrMetallicRoughness.metallicFactor = metallic / 255.0;
    factors.pbrMetallicRoughness.roughnessFactor = roughness / 255.0;
    const Image with_texture = render(a, Shading::lit);
    const Image with_factors = render(lit_plane(g, factors), Shading::lit);
    EXPECT_LT(max_difference(with_texture, with_factors), 4e-3)
        << "roughness " << roughness << ", metallic " << metallic;
    // Control: ignoring the texture (the factors 1, 1) would look different.
    EXPECT_GT(max_difference(with_texture, render(lit_plane(g, textured), Shading::lit)), 0.02);
  }
}

TEST_P(MaterialTest, OcclusionTextureDarkensOnlyTheAmbientTerm) {
  const Geometry g = GetParam();
  tinygltf::Material plain;
  plain.pbrMetallicRoughness.baseColorFactor = {0.9, 0.9, 0.9, 1};
  plain.pbrMetallicRoughness.metallicFactor = 0;
  for (double strength : {1.0, 0.5}) {
    Scene occluded = lit_plane(g, plain);
    occluded.document.materials[0].occlusionTexture.index =
        add_constant_texture(occluded, 64, 0, 0);
    occluded.document.materials[0].occlusionTexture.strength = strength;
    const double ao = 1 + strength * (64 / 255.0 - 1);
    const double ambient = 0.5;
    const Image a = render(occluded, Shading::lit, ambient);
    const Image b = render(lit_plane(g, plain), Shading::lit, ambient * ao);
    EXPECT_LT(max_difference(a, b), 4e-3) << "strength " << strength;
    EXPECT_GT(max_difference(a, render(lit_plane(g, plain), Shading::lit, ambient)), 0.05)
        << "strength " << strength;
  }
  // Direct light is not occluded.
  Scene occluded = lit_plane(g, plain);
  occluded.document.materials[0].occlusionTexture.index = add_constant_texture(occluded, 64, 0, 0);
  EXPECT_LT(max_difference(render(occluded, Shading::lit, 0),
                           render(lit_plane(g, plain), Shading::lit, 0)),
            1e-3);
}

// A base colour texture the renderer cannot decode (only a KTX2 image, KHR_texture_basisu;
// or a core source that is not an image) is drawn in the material's colour, with a warning
// naming the texture or image; one that has only a WebP image (EXT_texture_webp) is drawn
// from it.
TEST_P(MaterialTest, UndecodableTexturesFallBackToTheColourWithAWarning) {
  const Geometry g = GetParam();
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorFactor = {0.8, 0.5, 0.3, 1};
  Scene plain = lit_plane(g, m);
  const Image expected = render(plain, Shading::lit, 0.5);
  for (const bool ktx2_only : {true, false}) {
    Scene s = lit_plane(g, m);
    const int texture = add_constant_texture(s, 0, 255, 0);  // green, if it were drawn
    tinygltf::Image& image = s.document.images.back();
    if (ktx2_only) {
      image.mimeType = "image/ktx2";
      image.image.assign({0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'});
      tinygltf::Value::Object basisu;
      basisu["source"] = tinygltf::Value(int(s.document.images.size() - 1));
      s.document.textures[std::size_t(texture)].extensions["KHR_texture_basisu"] =
          tinygltf::Value(basisu);
      s.document.textures[std::size_t(texture)].source = -1;
    } else {
      image.image.resize(16);  // a cut PNG
    }
    s.document.materials[0].pbrMetallicRoughness.baseColorTexture.index = texture;
    std::vector<std::string> warnings;
    const auto& root = s.document.extensions.at("CURVIFY_curved_space");
    Renderer renderer(s, [&](const std::string& w) { warnings.push_back(w); });
    RenderSettings rs = settings(Shading::lit);
    rs.ambient = 0.5;
    const Image got = renderer.render(
        pose_scene(s), front_camera(*parse_geometry(root.Get("geometry").Get<std::string>())), rs);
    EXPECT_LT(max_difference(got, expected), 1e-3) << (ktx2_only ? "KTX2" : "cut PNG");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find(ktx2_only ? "textures[0] has no image curvify-view can decode"
                                         : "images[0] cannot be decoded"),
              std::string::npos)
        << warnings[0];
    EXPECT_NE(warnings[0].find("drawn untextured, in the material's colour"), std::string::npos)
        << warnings[0];
  }
  // WebP only: drawn from the EXT_texture_webp image (a PNG's bytes here: OpenImageIO decodes
  // by content), so the texture's green shows.
  Scene s = lit_plane(g, m);
  const int texture = add_constant_texture(s, 0, 255, 0);
  tinygltf::Value::Object webp;
  webp["source"] = tinygltf::Value(int(s.document.images.size() - 1));
  s.document.textures[std::size_t(texture)].extensions["EXT_texture_webp"] = tinygltf::Value(webp);
  s.document.textures[std::size_t(texture)].source = -1;
  s.document.materials[0].pbrMetallicRoughness.baseColorTexture.index = texture;
  EXPECT_GT(max_difference(render(s, Shading::lit, 0.5), expected), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Geometries, MaterialTest,
                         ::testing::Values(Geometry::euclidean, Geometry::hyperbolic,
                                           Geometry::elliptic, Geometry::spherical),
                         [](const auto& info) { return std::string(geometry_name(info.param)); });

}  // namespace
}  // namespace curvify::testing
