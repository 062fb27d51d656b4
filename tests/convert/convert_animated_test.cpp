// Curved skins and 4D morph targets (docs/format.md, sections 4.1 and 8.1), by hand: two joints,
// the second bending 90 degrees in hyperbolic space; a morph target at weight 1; the Euclidean
// limit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "convert_checks.h"

namespace curvify::test {
namespace {

// A strip along +y from y = 0 to y = 4 (x in [-0.5, 0.5]), vertices at y = 0, 1, 2, 3, 4:
// those below y = 2 weighted 1 to joint 0 (at the origin), the others 1 to joint 1 (at y = 2,
// child of joint 0). The mesh node is a root at the identity.
struct Arm {
  Scene scene = empty_scene();
  int joint0 = -1, joint1 = -1, mesh_node = -1;
};

Arm two_joint_arm() {
  Arm a;
  MeshSpec m;
  for (int row = 0; row <= 4; ++row)
    for (const float x : {-0.5f, 0.5f}) m.positions.insert(m.positions.end(), {x, float(row), 0});
  for (std::uint32_t row = 0; row < 4; ++row) {
    const std::uint32_t v = row * 2;
    m.indices.insert(m.indices.end(), {v, v + 1, v + 3, v, v + 3, v + 2});
  }
  const int mesh = add_mesh(a.scene, m);
  auto& prim = a.scene.document.meshes[mesh].primitives[0];
  AccessorData joints;
  joints.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  joints.type = TINYGLTF_TYPE_VEC4;
  joints.count = 10;
  std::vector<float> weights;
  for (std::size_t i = 0; i < 10; ++i) {
    joints.bytes.insert(joints.bytes.end(), {std::uint8_t(i >= 4 ? 1 : 0), 0, 0, 0});
    weights.insert(weights.end(), {1.f, 0, 0, 0});
  }
  prim.attributes["JOINTS_0"] = a.scene.add_accessor(joints);
  prim.attributes["WEIGHTS_0"] =
      a.scene.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, weights));
  a.joint0 = add_node(a.scene, -1);
  a.joint1 = add_node(a.scene, -1, {0, 2, 0}, {}, {1, 1, 1}, a.joint0);
  tinygltf::Skin skin;
  skin.joints = {a.joint0, a.joint1};
  std::vector<float> ibm(32, 0.f);
  for (int k : {0, 5, 10, 15, 16, 21, 26, 31}) ibm[std::size_t(k)] = 1;
  ibm[16 + 13] = -2;  // joint 1 at y = 2: IBM = T(0, -2, 0)
  skin.inverseBindMatrices =
      a.scene.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_MAT4, ibm));
  a.scene.document.skins.push_back(skin);
  a.mesh_node = add_node(a.scene, mesh);
  a.scene.document.nodes[a.mesh_node].skin = 0;
  return a;
}

Mat4 curved_matrix(const Scene& s, int node) {
  return *curved_space::node_matrix(s.document.nodes[node]);
}

Vec4 read4(const AccessorData& d, std::size_t i) {
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2), d.get(i, 3)};
}

// The drawn points of the arm for curved joint world matrices c0, c1 (section 8.1).
std::vector<Point4> skinned(const Scene& s, Geometry g, const Mat4& c0, const Mat4& c1) {
  const auto b = curved_space::skin_inverse_bind_matrices(s.document.skins[0], "skins[0]");
  EXPECT_TRUE(b);
  if (!b) return {};
  const auto& prim = s.document.meshes[0].primitives[0];
  Mat4 frame = Mat4::identity();
  if (auto f = curved_space::primitive_frame(prim)) frame = *f;
  const AccessorData& p4 = s.accessor(prim.attributes.at("_POSITION4D"));
  const AccessorData& joints = s.accessor(prim.attributes.at("JOINTS_0"));
  std::vector<Point4> out;
  for (std::size_t i = 0; i < p4.count; ++i) {
    const Mat4 m = (joints.get(i, 0) == 1 ? c1 : c0) * (*b)[std::size_t(joints.get(i, 0))];
    out.push_back(project_to_geometry(g, m * (frame * read4(p4, i))));
  }
  return out;
}

TEST(ConvertAnimated, TwoJointsBendingNinetyDegreesInHyperbolicSpaceMoveRigidly) {
  for (const Placement placement : {Placement::object, Placement::world}) {
    Arm a = two_joint_arm();
    ConvertOptions o;
    o.geometry = Geometry::hyperbolic;
    o.radius = 2;
    o.refine = Refine::none;
    o.placement = placement;
    convert_scene(a.scene, o);
    const Scene& s = a.scene;
    const Geometry g = o.geometry;
    const CheckResult check = check_converted(s, 0);
    for (const auto& f : check.failures) ADD_FAILURE() << f;
    const int j0 = a.joint0, j1 = a.joint1;
    // The curved world matrices of the joints at rest, and with joint 1 turned 90 degrees about
    // z (its local rotation; its translation stays (0, 2, 0)).
    const Mat4 c0 = curved_matrix(s, j0);
    const Mat4 c1 = c0 * curved_matrix(s, j1);
    const Quat quarter{0, 0, std::sin(std::numbers::pi / 4), std::cos(std::numbers::pi / 4)};
    const Mat4 c1_bent = c0 * node_isometry(g, {0, 2, 0}, quarter, *o.radius).m;
    // Bind pose: the static port C_N F p4 (here C_N = I).
    const std::vector<Point4> rest = skinned(s, g, c0, c1);
    const auto& prim = s.document.meshes[0].primitives[0];
    Mat4 frame = Mat4::identity();
    if (auto f = curved_space::primitive_frame(prim)) frame = *f;
    const AccessorData& p4 = s.accessor(prim.attributes.at("_POSITION4D"));
    const int mesh_node =
        placement == Placement::world ? int(s.document.nodes.size()) - 1 : a.mesh_node;
    ASSERT_EQ(s.document.nodes[mesh_node].mesh, 0);
    const Mat4 cn = curved_matrix(s, mesh_node);
    for (std::size_t i = 0; i < rest.size(); ++i)
      EXPECT_LT(distance(g, rest[i], project_to_geometry(g, cn * (frame * read4(p4, i)))), 1e-6);
    const std::vector<Point4> bent = skinned(s, g, c0, c1_bent);
    // Distances between vertices of one joint: unchanged (relative 1e-5).
    for (std::size_t i = 0; i < bent.size(); ++i)
      for (std::size_t k = i + 1; k < bent.size(); ++k) {
        if ((i >= 4) != (k >= 4)) continue;
        const double before = distance(g, rest[i], rest[k]), after = distance(g, bent[i], bent[k]);
        EXPECT_NEAR(after, before, 1e-5 * before) << i << " " << k;
      }
    // The geodesic midpoint of the two tip vertices lies on the y axis beyond joint 1 (by
    // symmetry), at some distance e from it. Turned by a right angle at joint 1 it keeps e, and by
    // the hyperbolic law of cosines for a right angle, cosh c = cosh 1 cosh e from the origin
    // (joint 1 is 2 / R = 1 from the origin).
    const Point4 joint_rest{c1 * origin().v}, joint_bent{c1_bent * origin().v};
    const Point4 mid_rest = geodesic_midpoint(g, rest[8], rest[9]);
    const Point4 mid = geodesic_midpoint(g, bent[8], bent[9]);
    const double e = distance(g, joint_rest, mid_rest);
    EXPECT_NEAR(distance(g, origin(), joint_bent), 1.0, 1e-9);
    EXPECT_NEAR(distance(g, joint_bent, mid), e, 1e-6);
    EXPECT_NEAR(std::cosh(distance(g, origin(), mid)), std::cosh(1.0) * std::cosh(e), 1e-5);
    // And it moved: the rest tip is at distance 2 on the y axis.
    EXPECT_GT(distance(g, geodesic_midpoint(g, rest[8], rest[9]), mid), 1.0);
  }
}

TEST(ConvertAnimated, EuclideanSkinsAreGltfSkinning) {
  Arm a = two_joint_arm();
  ConvertOptions o;
  o.geometry = Geometry::euclidean;
  o.radius = 2;
  o.refine = Refine::none;
  convert_scene(a.scene, o);
  const Scene& s = a.scene;
  const auto b = curved_space::skin_inverse_bind_matrices(s.document.skins[0], "skins[0]");
  ASSERT_TRUE(b);
  const AccessorData& ibm = s.accessor(s.document.skins[0].inverseBindMatrices);
  // Curved units: translations divided by R (exp(X) = (X, 1), X = P / R).
  for (std::size_t j = 0; j < 2; ++j)
    for (int k = 0; k < 16; ++k)
      EXPECT_NEAR((*b)[j].m[std::size_t(k)], ibm.get(j, k) / (k >= 12 && k < 15 ? 2 : 1), 1e-12);
  // Bent: C_1 B_1 P is glTF's W_1 IBM_1 P, the rotation by 90 degrees about (0, 2, 0).
  const Quat quarter{0, 0, std::sin(std::numbers::pi / 4), std::cos(std::numbers::pi / 4)};
  const Mat4 c1 = node_isometry(Geometry::euclidean, {0, 2, 0}, quarter, 2).m;
  const std::vector<Point4> bent = skinned(s, Geometry::euclidean, Mat4::identity(), c1);
  const AccessorData& P = s.accessor(s.document.meshes[0].primitives[0].attributes.at("POSITION"));
  for (std::size_t i = 4; i < bent.size(); ++i) {
    const double x = P.get(i, 0), y = P.get(i, 1) - 2;  // about (0, 2): (x, y) -> (-y, x)
    EXPECT_NEAR(bent[i].v.x * 2, -y, 1e-6);
    EXPECT_NEAR(bent[i].v.y * 2, 2 + x, 1e-6);
  }
}

// Every morph target at weight 1 is the port of the fallback's target (check_converted's morph
// check), in three geometries and both placements, refined; deltas tangent at the base point.
TEST(ConvertAnimated, MorphTargetsAtWeightOneAreThePortOfTheTarget) {
  for (const Geometry g :
       {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical, Geometry::euclidean})
    for (const Placement placement : {Placement::object, Placement::world}) {
      Scene s = morphing_scene();
      ConvertOptions o;
      o.geometry = g;
      o.radius = 6;
      o.tolerance = 0.01;
      o.placement = placement;
      convert_scene(s, o);
      const CheckResult check = check_converted(s, 0.01);
      for (const auto& f : check.failures) ADD_FAILURE() << geometry_name(g) << ": " << f;
      std::size_t with_deltas = 0;
      double worst_pose = 0;  // the tolerance holds at every target at weight 1 (section 6)
      for (const auto& p : s.document.meshes[0].primitives) {
        ASSERT_EQ(p.targets.size(), std::size_t(kMorphTargets));
        const AccessorData& P = s.accessor(p.attributes.at("POSITION"));
        const std::vector<std::uint32_t> idx = s.accessor(p.indices).to_indices();
        for (const auto& t : p.targets) {
          with_deltas += t.count("_POSITION4D") && t.count("_NORMAL4D");
          const AccessorData& d = s.accessor(t.at("POSITION"));
          auto x = [&](std::uint32_t v) {
            return Vec3{P.get(v, 0) + d.get(v, 0), P.get(v, 1) + d.get(v, 1),
                        P.get(v, 2) + d.get(v, 2)};
          };
          for (std::size_t k = 0; k + 2 < idx.size(); k += 3)
            worst_pose = std::max(
                worst_pose, triangle_deviation(g, 6, x(idx[k]), x(idx[k + 1]), x(idx[k + 2])) * 6);
        }
      }
      EXPECT_LE(worst_pose, 0.01 * (1 + 1e-6)) << geometry_name(g);
      EXPECT_EQ(with_deltas, std::size_t(3 * kMorphTargets));
      EXPECT_EQ(s.document.extensions.at(std::string(curved_space::kExtension))
                    .Get("version")
                    .GetNumberAsInt(),
                curved_space::kVersion);
    }
}

TEST(ConvertAnimated, FilesWithoutSkinsOrMorphsStateVersionTwo) {
  Scene s = empty_scene();
  add_node(s, add_mesh(s, cube({3, 0, 0})));
  ConvertOptions o;
  o.radius = 10;
  convert_scene(s, o);
  EXPECT_EQ(s.document.extensions.at(std::string(curved_space::kExtension))
                .Get("version")
                .GetNumberAsInt(),
            curved_space::kStaticVersion);
}

}  // namespace
}  // namespace curvify::test
