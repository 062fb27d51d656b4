// Skinned poses (docs/format.md, sections 6 and 8): the fallback of a skin under a scaled
// armature deforms as the source does in every pose, for both placements, 4 and 8 influences and
// a scale channel; refinement holds the tolerance at every sampled pose of every animation.
#include <gtest/gtest.h>

#include <cmath>

#include "convert_checks.h"
#include "skinned_tube.h"

namespace curvify::test {
namespace {

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    d = std::max(d, length(a[i] - b[i]));
  return d;
}

TEST(ConvertSkinPoses, FallbackUnderAScaledArmatureDeformsAsTheSourceInEveryPose) {
  struct Case {
    double scale;
    int influences;
    bool scale_channel;
  };
  for (const Case k : {Case{0.5, 4, false}, Case{2, 8, false}, Case{0.01, 4, true}})
    for (const Placement placement : {Placement::object, Placement::world}) {
      SCOPED_TRACE(std::string(placement == Placement::world ? "world" : "object") +
                   " placement, armature scale " + std::to_string(k.scale) + ", " +
                   std::to_string(k.influences) + " influences");
      SkinnedTubeSpec spec;
      spec.armature_scale = k.scale;
      spec.influences = k.influences;
      spec.joints = k.influences == 8 ? 8 : 3;
      spec.scale_channel = k.scale_channel;
      SkinnedTube t = skinned_tube(spec);
      const Scene source = t.scene;
      const std::vector<PoseSample> poses = pose_samples(source, 16);
      ASSERT_EQ(poses.size(), 3u);
      ConvertOptions o;
      o.geometry = Geometry::hyperbolic;
      o.placement = placement;
      o.refine = Refine::none;
      convert_scene(t.scene, o);
      const CheckResult check = check_converted(t.scene, 0);
      for (const auto& f : check.failures) ADD_FAILURE() << f;
      const auto& prim = t.scene.document.meshes[0].primitives[0];
      EXPECT_EQ(prim.attributes.count("JOINTS_1"), k.influences == 8 ? 1u : 0u);
      EXPECT_EQ(prim.attributes.count("WEIGHTS_1"), k.influences == 8 ? 1u : 0u);
      for (const PoseSample& pose : poses) {
        const std::vector<Vec3> want = fallback_skinned_points(source, t.mesh_node, pose);
        const std::vector<Vec3> got = fallback_skinned_points(t.scene, t.mesh_node, pose);
        // The tube spans 4 armature units; float keys and matrices: 1e-5 of that.
        EXPECT_LT(max_distance(want, got), 4e-5 * k.scale) << pose_name(source, pose);
      }
    }
}

// The largest triangle deviation (source units) of the fallback's skinned pose of `node`, in the
// node's frame (where the converter ported the mesh), over every pose.
struct WorstPose {
  double deviation = 0;
  std::string pose;
};
WorstPose worst_skinned_pose(const Scene& s, int node, double radius, Geometry g) {
  WorstPose worst;
  const auto& prim =
      s.document.meshes[std::size_t(s.document.nodes[std::size_t(node)].mesh)].primitives[0];
  const std::vector<std::uint32_t> idx = s.accessor(prim.indices).to_indices();
  for (const PoseSample& pose : pose_samples(s, 16)) {
    const Mat4 to_node =
        inverse(Geometry::euclidean,
                Isometry{posed_fallback_world_matrices(s, pose)[std::size_t(node)]})
            .m;
    std::vector<Vec3> x = fallback_skinned_points(s, node, pose);
    for (Vec3& v : x) v = (to_node * Vec4{v.x, v.y, v.z, 1}).xyz();
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const double d =
          radius * triangle_deviation(g, radius, x[idx[t]], x[idx[t + 1]], x[idx[t + 2]]);
      if (d > worst.deviation) worst = {d, pose_name(s, pose)};
    }
  }
  return worst;
}

TEST(ConvertSkinPoses, RefinementHoldsTheToleranceAtEverySampledPose) {
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical})
    for (const Placement placement : {Placement::object, Placement::world}) {
      SCOPED_TRACE(std::string(geometry_name(g)) + ", " +
                   (placement == Placement::world ? "world" : "object") + " placement");
      SkinnedTubeSpec spec;
      spec.bend = 2.5;
      spec.armature_scale = 0.5;
      SkinnedTube t = skinned_tube(spec);
      ConvertOptions o;
      o.geometry = g;
      o.placement = placement;
      o.radius = 2;
      o.tolerance = 0.002;
      // The base pose alone (no animation) as a reference: refinement in the bind pose only.
      Scene still = t.scene;
      still.document.animations.clear();
      const ConvertReport base = convert_scene(still, o);
      const ConvertReport r = convert_scene(t.scene, o);
      const CheckResult check = check_converted(t.scene, *o.tolerance);
      for (const auto& f : check.failures) ADD_FAILURE() << f;
      const WorstPose worst = worst_skinned_pose(t.scene, t.mesh_node, r.radius, g);
      EXPECT_LE(worst.deviation, *o.tolerance * (1 + 1e-6)) << worst.pose;
      ASSERT_TRUE(r.worst_pose_deviation);
      EXPECT_LE(*r.worst_pose_deviation, *o.tolerance * (1 + 1e-6));
      EXPECT_NE(r.worst_pose.find("animations[0] 'bend' at "), std::string::npos) << r.worst_pose;
      EXPECT_FALSE(base.worst_pose_deviation);
      // The poses needed more triangles than the bind pose: the mesh refined in the bind pose
      // alone, skinned by the same converted skin and animation, fails the tolerance in some pose.
      EXPECT_GT(r.triangles_out, base.triangles_out);
      Scene bind_only = t.scene;
      auto& prim = bind_only.document.meshes[0].primitives[0];
      const auto& still_prim = still.document.meshes[0].primitives[0];
      prim.attributes.clear();
      for (const char* name : {"POSITION", "JOINTS_0", "WEIGHTS_0"})
        prim.attributes[name] =
            bind_only.add_accessor(still.accessor(still_prim.attributes.at(name)));
      prim.indices = bind_only.add_accessor(still.accessor(still_prim.indices));
      EXPECT_GT(worst_skinned_pose(bind_only, t.mesh_node, base.radius, g).deviation, *o.tolerance);
    }
}

}  // namespace
}  // namespace curvify::test
