// A skinned, animated tube for the tests of skinned poses (docs/format.md, sections 6 and 8.1):
// a closed-ring tube along +y under an "Armature" node (optionally scaled, as exported
// characters often are), a chain of joints along its axis with weights that blend smoothly
// between neighbouring joints (4 or 8 influences a vertex: JOINTS_0/WEIGHTS_0, and
// JOINTS_1/WEIGHTS_1 for 8), and one animation that bends every joint about z and moves the
// root joint (translation keys in the Armature's unscaled units).
#pragma once

#include "convert_checks.h"
#include "curvify/fallback_pose.h"

namespace curvify::test {

struct SkinnedTubeSpec {
  int joints = 3;     // along the axis, evenly from y = 0
  int rings = 9;      // vertex rings from y = 0 to y = length
  int segments = 12;  // vertices a ring
  double length = 4, radius = 0.3;
  double armature_scale = 1;   // uniform scale of the Armature node
  int influences = 4;          // 4 or 8 a vertex
  double bend = 1.5;           // radians, the whole chain at the animation's middle key
  bool scale_channel = false;  // the last joint also scales (x 1.5 at the middle key)
};

struct SkinnedTube {
  Scene scene = empty_scene();
  int armature = -1, mesh_node = -1;
  std::vector<int> joints;
};

SkinnedTube skinned_tube(const SkinnedTubeSpec& spec = {});

// The fallback's skinned points of `node`'s mesh (primitive 0, every vertex) in world space, at a
// pose (glTF skinning: sum_k w_k W_j(t) IBM_j POSITION).
std::vector<Vec3> fallback_skinned_points(const Scene& s, int node, const PoseSample& pose);

}  // namespace curvify::test
