// Exact tiny cases for curvify_convert, worked out by hand from docs/format.md and math.md.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "convert_checks.h"

namespace curvify::test {
namespace {

const std::string kExt(curved_space::kExtension);

Vec4 vertex4(const Scene& s, int mesh, const char* attribute, std::size_t i) {
  const auto& p = s.document.meshes[mesh].primitives[0];
  const AccessorData& d = s.accessor(p.attributes.at(attribute));
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2), d.get(i, 3)};
}

Vec3 vertex3(const Scene& s, int mesh, const char* attribute, std::size_t i) {
  const auto& p = s.document.meshes[mesh].primitives[0];
  const AccessorData& d = s.accessor(p.attributes.at(attribute));
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2)};
}

std::vector<double> node_matrix(const Scene& s, int node) {
  const auto& v = s.document.nodes[node].extensions.at(kExt).Get("matrix");
  std::vector<double> m;
  for (int i = 0; i < 16; ++i) m.push_back(v.Get(i).GetNumberAsDouble());
  return m;
}

void expect_valid(const Scene& s, double tolerance) {
  const CheckResult r = check_converted(s, tolerance);
  for (const auto& f : r.failures) ADD_FAILURE() << f;
}

MeshSpec one_triangle() {
  MeshSpec m;
  m.positions = {2, 0, 0, 0, 2, 0, 0, 0, 2};
  m.normals = {1, 0, 0, 0, 0, 1, 0, 1, 0};
  m.indices = {0, 1, 2};
  return m;
}

// One triangle, R = 4, refine none: p = (sinh d X / d, cosh d) with X = P / R, d = 0.5; the
// normal (1, 0, 0) at (2, 0, 0) is radial: T(p) (N, 0) = (cosh d, 0, 0, sinh d); the normal
// (0, 0, 1) at (0, 2, 0) is orthogonal to P and stays (0, 0, 1, 0).
TEST(ConvertExact, OneTriangleHyperbolicByHand) {
  Scene s = empty_scene();
  add_node(s, add_mesh(s, one_triangle()));
  ConvertOptions o;
  o.radius = 4;
  o.refine = Refine::none;
  const ConvertReport r = convert_scene(s, o);
  EXPECT_EQ(r.triangles_in, 1u);
  EXPECT_EQ(r.triangles_out, 1u);
  EXPECT_EQ(r.radius, 4);
  const double sh = std::sinh(0.5), ch = std::cosh(0.5);
  const Vec4 p0 = vertex4(s, 0, "_POSITION4D", 0), p1 = vertex4(s, 0, "_POSITION4D", 1);
  EXPECT_NEAR(p0.x, sh, 1e-7);
  EXPECT_NEAR(p0.y, 0, 1e-7);
  EXPECT_NEAR(p0.w, ch, 1e-7);
  EXPECT_NEAR(p1.y, sh, 1e-7);
  EXPECT_NEAR(p1.w, ch, 1e-7);
  const Vec4 n0 = vertex4(s, 0, "_NORMAL4D", 0), n1 = vertex4(s, 0, "_NORMAL4D", 1);
  EXPECT_NEAR(n0.x, ch, 1e-7);
  EXPECT_NEAR(n0.w, sh, 1e-7);
  EXPECT_NEAR(n1.x, 0, 1e-7);
  EXPECT_NEAR(n1.z, 1, 1e-7);
  EXPECT_NEAR(n1.w, 0, 1e-7);
  // The fallback is untouched; the extension is used, never required.
  EXPECT_EQ(vertex3(s, 0, "POSITION", 0), (Vec3{2, 0, 0}));
  const auto& root = s.document.extensions.at(kExt);
  EXPECT_EQ(root.Get("geometry").Get<std::string>(), "hyperbolic");
  EXPECT_EQ(root.Get("placement").Get<std::string>(), "object");
  EXPECT_EQ(root.Get("mapping").Get<std::string>(), "exponential");
  EXPECT_DOUBLE_EQ(root.Get("radius").GetNumberAsDouble(), 4);
  EXPECT_FALSE(root.Has("tolerance"));
  EXPECT_TRUE(s.document.extensionsRequired.empty());
  expect_valid(s, 0);
}

TEST(ConvertExact, OneTriangleEllipticAndEuclideanByHand) {
  for (const Geometry g : {Geometry::elliptic, Geometry::euclidean}) {
    Scene s = empty_scene();
    add_node(s, add_mesh(s, one_triangle()));
    ConvertOptions o;
    o.geometry = g;
    o.radius = 4;
    o.refine = Refine::none;
    convert_scene(s, o);
    const Vec4 p0 = vertex4(s, 0, "_POSITION4D", 0);
    const Vec4 n0 = vertex4(s, 0, "_NORMAL4D", 0);
    if (g == Geometry::elliptic) {
      EXPECT_NEAR(p0.x, std::sin(0.5), 1e-7);
      EXPECT_NEAR(p0.w, std::cos(0.5), 1e-7);
      // T(q) (N, 0) for radial N: (cos d, 0, 0, -sin d).
      EXPECT_NEAR(n0.x, std::cos(0.5), 1e-7);
      EXPECT_NEAR(n0.w, -std::sin(0.5), 1e-7);
    } else {
      EXPECT_NEAR(p0.x, 0.5, 1e-7);  // (P / R, 1)
      EXPECT_NEAR(p0.w, 1, 1e-7);
      EXPECT_NEAR(n0.x, 1, 1e-7);
      EXPECT_NEAR(n0.w, 0, 1e-7);
    }
    expect_valid(s, 0);
  }
}

// A node translated by t = (6, 0, 0) with R = 4: its matrix is T(exp((1.5, 0, 0))), the boost
// with cosh 1.5 on the diagonal and sinh 1.5 in the x-w corners (column-major).
TEST(ConvertExact, NodeTranslationBecomesBoost) {
  Scene s = empty_scene();
  const int n = add_node(s, add_mesh(s, one_triangle()), {6, 0, 0});
  ConvertOptions o;
  o.radius = 4;
  o.refine = Refine::none;
  convert_scene(s, o);
  const auto m = node_matrix(s, n);
  const double ch = std::cosh(1.5), sh = std::sinh(1.5);
  const double expect[16] = {ch, 0, 0, sh, 0, 1, 0, 0, 0, 0, 1, 0, sh, 0, 0, ch};
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(m[i], expect[i], 1e-12) << i;
  EXPECT_EQ(s.document.nodes[n].translation, (std::vector<double>{6, 0, 0}));
  expect_valid(s, 0);
}

TEST(ConvertExact, NodeRotationAndTranslation) {
  Scene s = empty_scene();
  const double a = std::numbers::pi / 2;  // 90 degrees about z
  const int n =
      add_node(s, add_mesh(s, one_triangle()), {0, 2, 0}, {0, 0, std::sin(a / 2), std::cos(a / 2)});
  ConvertOptions o;
  o.geometry = Geometry::spherical;
  o.radius = 2;
  o.refine = Refine::none;
  convert_scene(s, o);
  // T(exp((0, 1, 0))) Rot: column 0 = Rot e_x = e_y, moved by T: (0, cos 1, 0, -sin 1).
  const auto m = node_matrix(s, n);
  EXPECT_NEAR(m[0], 0, 1e-12);
  EXPECT_NEAR(m[1], std::cos(1.0), 1e-12);
  EXPECT_NEAR(m[3], -std::sin(1.0), 1e-12);
  // Column 3: the node's position exp((0, 1, 0)) = (0, sin 1, 0, cos 1).
  EXPECT_NEAR(m[13], std::sin(1.0), 1e-12);
  EXPECT_NEAR(m[15], std::cos(1.0), 1e-12);
  expect_valid(s, 0);
}

// Scale (-2, 1, 1) has a negative determinant: it is baked into the positions, the node loses
// it, and the winding is reversed so that the face still points along its normal.
TEST(ConvertExact, NegativeScaleIsBakedAndFlipsWinding) {
  Scene s = empty_scene();
  MeshSpec m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  m.indices = {0, 1, 2};
  const int n = add_node(s, add_mesh(s, m), {1, 0, 0}, {}, {-2, 1, 1});
  ConvertOptions o;
  o.radius = 10;
  o.refine = Refine::none;
  o.gpu_order = false;  // vertices stay where the checks below look for them
  convert_scene(s, o);
  EXPECT_TRUE(s.document.nodes[n].scale.empty());
  const int mesh = s.document.nodes[n].mesh;
  const auto& prim = s.document.meshes[mesh].primitives[0];
  const AccessorData& pos = s.accessor(prim.attributes.at("POSITION"));
  EXPECT_EQ(pos.get(1, 0), -2);
  EXPECT_EQ(pos.get(2, 1), 1);
  const auto idx = s.accessor(prim.indices).to_indices();
  ASSERT_EQ(idx.size(), 3u);
  auto p = [&](std::uint32_t i) { return Vec3{pos.get(i, 0), pos.get(i, 1), pos.get(i, 2)}; };
  const Vec3 face = cross(p(idx[1]) - p(idx[0]), p(idx[2]) - p(idx[0]));
  const AccessorData& nrm = s.accessor(prim.attributes.at("NORMAL"));
  EXPECT_GT(dot(face, Vec3{nrm.get(0, 0), nrm.get(0, 1), nrm.get(0, 2)}), 0);
  EXPECT_EQ(nrm.get(0, 2), 1);
  expect_valid(s, 0);
}

// A parent scaled by (2, 1, 1) with a child at (1, 0, 0): the child's fallback translation
// becomes (2, 0, 0) (the Euclidean world position is kept) and its mesh carries the scale.
// A mesh used by nodes of different scales is duplicated.
TEST(ConvertExact, ParentScaleMovesChildAndDuplicatesSharedMesh) {
  Scene s = empty_scene();
  const int mesh = add_mesh(s, one_triangle());
  const int parent = add_node(s, -1, {}, {}, {2, 1, 1});
  const int child = add_node(s, mesh, {1, 0, 0}, {}, {1, 1, 1}, parent);
  const int plain = add_node(s, mesh, {0, 0, 5});
  ConvertOptions o;
  o.radius = 10;
  o.refine = Refine::none;
  convert_scene(s, o);
  EXPECT_EQ(s.document.nodes[child].translation, (std::vector<double>{2, 0, 0}));
  EXPECT_TRUE(s.document.nodes[parent].scale.empty());
  EXPECT_EQ(s.document.meshes.size(), 2u);
  EXPECT_NE(s.document.nodes[child].mesh, s.document.nodes[plain].mesh);
  const int scaled = s.document.nodes[child].mesh;
  const AccessorData& pos =
      s.accessor(s.document.meshes[scaled].primitives[0].attributes.at("POSITION"));
  EXPECT_EQ(pos.get(0, 0), 4);  // (2, 0, 0) scaled by 2 in x
  const AccessorData& plain_pos = s.accessor(
      s.document.meshes[s.document.nodes[plain].mesh].primitives[0].attributes.at("POSITION"));
  EXPECT_EQ(plain_pos.get(0, 0), 2);
  expect_valid(s, 0);
}

// World placement: the hierarchy is flattened and baked, each primitive gets a frame
// F = T(exp(c / R)) around its bounding-box centre, and C F p4 = exp(W P / R) with small p4.
TEST(ConvertExact, WorldPlacementFrame) {
  Scene s = empty_scene();
  const int parent = add_node(s, -1, {40, 0, 0});
  const int child = add_node(s, add_mesh(s, cube({}, 2)), {0, 0, 10}, {}, {1, 1, 1}, parent);
  ConvertOptions o;
  o.radius = 10;
  o.placement = Placement::world;
  o.refine = Refine::none;
  convert_scene(s, o);
  EXPECT_TRUE(s.document.nodes[parent].children.empty());
  EXPECT_TRUE(s.document.nodes[child].translation.empty());
  const auto& prim = s.document.meshes[0].primitives[0];
  ASSERT_TRUE(prim.extensions.count(kExt));
  const auto& frame = prim.extensions.at(kExt).Get("frame");
  Mat4 F;
  for (int i = 0; i < 16; ++i) F.m[i] = frame.Get(i).GetNumberAsDouble();
  const Mat4 expect = translation(Geometry::hyperbolic, exp_map(Geometry::hyperbolic, {4, 0, 1})).m;
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(F.m[i], expect.m[i], 1e-9 * 30) << i;
  // Stored points lie near the frame's origin (the cube's curved extent, about 1.1 here: the
  // exponential map stretches it), far less than the frame's own distance (4.1).
  const AccessorData& p4 = s.accessor(prim.attributes.at("_POSITION4D"));
  for (std::size_t i = 0; i < p4.count; ++i)
    EXPECT_LT(distance(Geometry::hyperbolic, origin(),
                       Point4{{p4.get(i, 0), p4.get(i, 1), p4.get(i, 2), p4.get(i, 3)}}),
              1.5);
  // The fallback: positions in world coordinates (the cube's first corner is (-1, -1, 1)).
  EXPECT_EQ(s.accessor(prim.attributes.at("POSITION")).get(0, 0), 39);
  EXPECT_EQ(s.accessor(prim.attributes.at("POSITION")).get(0, 2), 11);
  expect_valid(s, 0);
}

TEST(ConvertExact, DeterministicOutput) {
  auto run = [] {
    Scene s = empty_scene();
    add_node(s, add_mesh(s, grid({20, 0, 5}, 30, 3)), {1, 2, 3});
    add_node(s, add_mesh(s, cube({0, 1, 0}, 3)), {-5, 0, 0}, {0, 0.6, 0, 0.8}, {1, 2, 1});
    ConvertOptions o;
    o.tolerance = 0.02;
    convert_scene(s, o);
    return s;
  };
  const Scene a = run(), b = run();
  ASSERT_EQ(a.data.size(), b.data.size());
  for (std::size_t i = 0; i < a.data.size(); ++i) EXPECT_EQ(a.data[i].bytes, b.data[i].bytes) << i;
  EXPECT_TRUE(a.document.nodes == b.document.nodes);
}

TEST(ConvertExact, FitPutsTheFarthestVertexAtTheGivenDistance) {
  for (const Placement placement : {Placement::object, Placement::world}) {
    Scene s = empty_scene();
    const int parent = add_node(s, -1, {3, 0, 0}, {0, 0.6, 0, 0.8});
    add_node(s, add_mesh(s, cube({}, 2)), {0, 0, 4}, {}, {1, 1, 1}, parent);
    ConvertOptions o;
    o.fit_distance = 1.5;
    o.placement = placement;
    o.refine = Refine::none;
    const ConvertReport r = convert_scene(s, o);
    EXPECT_NEAR(r.max_curved_distance, 1.5, 1e-6) << placement_name(placement);
  }
}

TEST(ConvertExact, DirectionalLightBecomesPointLight) {
  Scene s = empty_scene();
  add_node(s, add_mesh(s, cube({}, 2)));
  tinygltf::Light sun;
  sun.type = "directional";
  sun.intensity = 3;
  s.document.lights.push_back(sun);
  const int node =
      add_node(s, -1, {}, {-std::sin(std::numbers::pi / 4), 0, 0, std::cos(std::numbers::pi / 4)});
  tinygltf::Value::Object ref;
  ref["light"] = tinygltf::Value(0);
  s.document.nodes[node].extensions["KHR_lights_punctual"] = tinygltf::Value(ref);
  ConvertOptions o;
  o.radius = 10;
  o.refine = Refine::none;
  o.directional_light_distance = 20;
  std::vector<std::string> warnings;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  convert_scene(s, o);
  EXPECT_EQ(s.document.lights[0].type, "point");
  EXPECT_DOUBLE_EQ(s.document.lights[0].intensity, 3 * 400);
  EXPECT_FALSE(s.document.nodes[node].extensions.count("KHR_lights_punctual"));
  // The light came from the node's +z, rotated -90 degrees about x: +y.
  const auto& point = s.document.nodes.back();
  ASSERT_TRUE(point.extensions.count("KHR_lights_punctual"));
  ASSERT_EQ(point.translation.size(), 3u);
  EXPECT_NEAR(point.translation[1], 20, 1e-9);
  EXPECT_EQ(s.document.scenes[0].nodes.back(), int(s.document.nodes.size() - 1));
  bool warned = false;
  for (const auto& w : warnings) warned |= w.find("directional") != std::string::npos;
  EXPECT_TRUE(warned);
  expect_valid(s, 0);
}

TEST(ConvertExact, TranslationKeysFollowTheBakedParentScale) {
  Scene s = empty_scene();
  const int parent = add_node(s, -1, {}, {}, {3, 3, 3});
  const int child = add_node(s, add_mesh(s, one_triangle()), {1, 0, 0}, {}, {1, 1, 1}, parent);
  tinygltf::Animation anim;
  tinygltf::AnimationSampler sampler;
  sampler.input =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, std::vector<float>{0, 1}));
  sampler.output = s.add_accessor(
      AccessorData::from_floats(TINYGLTF_TYPE_VEC3, std::vector<float>{1, 0, 0, 2, 0, 0}));
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel ch;
  ch.sampler = 0;
  ch.target_node = child;
  ch.target_path = "translation";
  anim.channels.push_back(ch);
  s.document.animations.push_back(anim);
  ConvertOptions o;
  o.radius = 10;
  o.refine = Refine::none;
  convert_scene(s, o);
  const auto& a = s.document.animations[0];
  const AccessorData& out = s.accessor(a.samplers[a.channels[0].sampler].output);
  EXPECT_EQ(out.get(0, 0), 3);
  EXPECT_EQ(out.get(1, 0), 6);
  EXPECT_EQ(s.document.nodes[child].translation, (std::vector<double>{3, 0, 0}));
}

}  // namespace
}  // namespace curvify::test
