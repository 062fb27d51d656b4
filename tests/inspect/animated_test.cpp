// The inspector's checks of curved skins and 4D morph targets (docs/format.md, sections 4.1 and
// 8.1): the feature scenes and the walker sample pass them in three geometries and both
// placements, and a file with a broken inverse bind matrix or morph delta fails the check that
// names it.
#include <gtest/gtest.h>

#include <string>

#include "../convert/skinned_tube.h"
#include "curvify/convert.h"
#include "curvify/curved_space.h"
#include "curvify/inspect.h"
#include "scene_builder.h"

namespace curvify {
namespace {

InspectCheck named(const InspectReport& r, const std::string& name) {
  for (const InspectCheck& c : r.checks)
    if (c.name == name) return c;
  ADD_FAILURE() << "no check " << name;
  return InspectCheck();
}

// A scene converted with the curved distance of its farthest vertex fitted to 1.
Scene converted(Scene s, Geometry g, Placement placement) {
  ConvertOptions o;
  o.geometry = g, o.placement = placement, o.fit_distance = 1.0;
  convert_scene(s, o);
  return s;
}
Scene converted(const std::string& feature, Geometry g, Placement placement) {
  return converted(samples::make_feature_scene(feature), g, placement);
}

TEST(InspectAnimated, FeatureScenesPassInThreeGeometries) {
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical})
    for (const Placement placement : {Placement::object, Placement::world}) {
      SCOPED_TRACE(std::string(geometry_name(g)) + " " + std::string(placement_name(placement)));
      const InspectReport skinned = inspect_scene(converted("skinned", g, placement));
      for (const InspectCheck& c : skinned.checks)
        EXPECT_TRUE(c.passed) << c.name << " " << c.worst;
      EXPECT_GT(named(skinned, "skin_isometries").checked, 0u);
      EXPECT_GT(named(skinned, "skin_bind_pose").checked, 0u);
      EXPECT_GT(named(skinned, "skin_rigid_parts").checked, 0u);
      EXPECT_GT(named(skinned, "skin_tolerance").checked, 0u);
      const InspectReport morphed = inspect_scene(converted("morphed", g, placement));
      for (const InspectCheck& c : morphed.checks)
        EXPECT_TRUE(c.passed) << c.name << " " << c.worst;
      EXPECT_GT(named(morphed, "morph_deltas_tangent").checked, 0u);
      EXPECT_GT(named(morphed, "morph_targets_exact").checked, 0u);
    }
}

// The walker sample (a skinned figure walking through the museum, a flag of three morph
// targets): every check passes, and each skin and morph check sees its vertices.
TEST(InspectAnimated, WalkerSamplePassesInThreeGeometries) {
  const Scene source = samples::make_sample("walker");
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical})
    for (const Placement placement : {Placement::object, Placement::world}) {
      SCOPED_TRACE(std::string(geometry_name(g)) + " " + std::string(placement_name(placement)));
      const InspectReport r = inspect_scene(converted(source, g, placement));
      for (const InspectCheck& c : r.checks) EXPECT_TRUE(c.passed) << c.name << " " << c.worst;
      for (const char* check :
           {"skin_isometries", "skin_bind_pose", "skin_rigid_parts", "skin_tolerance",
            "morph_deltas_tangent", "morph_targets_exact", "morph_tolerance"})
        EXPECT_GT(named(r, check).checked, 0u) << check;
    }
}

// Eight influences a vertex (JOINTS_1/WEIGHTS_1) under a scaled armature: every check passes in
// three geometries, the skin checks see the vertices; the same file with its mesh refined in the
// bind pose alone fails skin_tolerance at a named pose.
TEST(InspectAnimated, EightInfluencesPassAndBindPoseRefinementFailsTheSkinnedPoses) {
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
    SCOPED_TRACE(geometry_name(g));
    test::SkinnedTubeSpec spec;
    spec.joints = 8, spec.influences = 8, spec.bend = 2.5, spec.armature_scale = 0.5;
    Scene s = test::skinned_tube(spec).scene;
    Scene still = s;
    still.document.animations.clear();
    ConvertOptions o;
    o.geometry = g, o.radius = 2, o.tolerance = 0.002;
    convert_scene(s, o);
    convert_scene(still, o);
    const InspectReport r = inspect_scene(s);
    for (const InspectCheck& c : r.checks) EXPECT_TRUE(c.passed) << c.name << " " << c.worst;
    EXPECT_GT(named(r, "skin_bind_pose").checked, 0u);
    EXPECT_GT(named(r, "skin_tolerance").checked, 0u);
    ASSERT_TRUE(s.document.meshes[0].primitives[0].attributes.count("WEIGHTS_1"));
    // The bind-pose refinement in the animated file.
    auto& prim = s.document.meshes[0].primitives[0];
    const auto& still_prim = still.document.meshes[0].primitives[0];
    for (auto& [name, acc] : prim.attributes)
      acc = s.add_accessor(still.accessor(still_prim.attributes.at(name)));
    prim.indices = s.add_accessor(still.accessor(still_prim.indices));
    const InspectCheck poses = named(inspect_scene(s), "skin_tolerance");
    EXPECT_FALSE(poses.passed);
    EXPECT_NE(poses.worst.find("animations[0] 'bend' at "), std::string::npos) << poses.worst;
  }
}

TEST(InspectAnimated, StaticFilesHaveNoAnimatedChecks) {
  Scene s = samples::make_feature_scene("instanced");
  ConvertOptions o;
  o.fit_distance = 1.0;
  convert_scene(s, o);
  for (const InspectCheck& c : inspect_scene(s).checks)
    EXPECT_TRUE(c.name.rfind("skin_", 0) != 0 && c.name.rfind("morph_", 0) != 0) << c.name;
}

TEST(InspectAnimated, BrokenInverseBindMatricesFail) {
  Scene s = converted("skinned", Geometry::hyperbolic, Placement::object);
  auto b = *curved_space::skin_inverse_bind_matrices(s.document.skins[0], "skins[0]");
  // Not an isometry: a scale.
  std::vector<Mat4> scaled = b;
  scaled[0](0, 0) *= 1.01;
  curved_space::set_skin_inverse_bind_matrices(s.document.skins[0], scaled);
  EXPECT_FALSE(named(inspect_scene(s), "skin_isometries").passed);
  // An isometry, but the wrong one: the bind pose moves.
  std::vector<Mat4> moved = b;
  for (Mat4& m : moved)
    m = translation(Geometry::hyperbolic, exp_map(Geometry::hyperbolic, {0.1, 0, 0})).m * m;
  curved_space::set_skin_inverse_bind_matrices(s.document.skins[0], moved);
  const InspectReport r = inspect_scene(s);
  EXPECT_TRUE(named(r, "skin_isometries").passed);
  EXPECT_FALSE(named(r, "skin_bind_pose").passed);
}

TEST(InspectAnimated, BrokenMorphDeltasFail) {
  Scene s = converted("morphed", Geometry::elliptic, Placement::object);
  auto& target = s.document.meshes[0].primitives[0].targets[0];
  ASSERT_TRUE(target.count("_POSITION4D"));
  AccessorData& d = s.accessor(target.at("_POSITION4D"));
  // Radial: neither tangent nor exact.
  const AccessorData& p4 =
      s.accessor(s.document.meshes[0].primitives[0].attributes.at("_POSITION4D"));
  for (int c = 0; c < 4; ++c) d.set(0, c, d.get(0, c) + 0.01 * p4.get(0, c));
  const InspectReport r = inspect_scene(s);
  EXPECT_FALSE(named(r, "morph_deltas_tangent").passed);
  // A radial delta projects back onto the same target point; scale it along the tangent instead.
  Scene t = converted("morphed", Geometry::elliptic, Placement::object);
  auto& target_t = t.document.meshes[0].primitives[0].targets[0];
  AccessorData& dt = t.accessor(target_t.at("_POSITION4D"));
  std::size_t moving = 0;
  while (moving < dt.count && dt.get(moving, 0) == 0 && dt.get(moving, 1) == 0 &&
         dt.get(moving, 2) == 0)
    ++moving;
  ASSERT_LT(moving, dt.count);
  for (int c = 0; c < 4; ++c) dt.set(moving, c, dt.get(moving, c) * 1.5);
  EXPECT_FALSE(named(inspect_scene(t), "morph_targets_exact").passed);
}

}  // namespace
}  // namespace curvify
