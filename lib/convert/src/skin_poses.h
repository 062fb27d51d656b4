// The poses of a skinned mesh unit at which refinement holds the tolerance (docs/format.md,
// section 6): the fallback posed by glTF skinning, each animation alone at its keyframes (at most
// kPosesPerAnimation of them, fallback_pose.h, evenly picked), in the unit's frame (where its baked
// POSITION lies). meshes.cpp refines each such pose like a morph target's pose.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "converter.h"
#include "curvify/fallback_pose.h"

namespace curvify::convert_detail {

// Rounds of refinement over all skinned poses: a split vertex takes the blended weights of its
// parents, so its skinned position is not exactly the blend of theirs; the poses are refined
// again from the vertices' real skinned positions until a round splits nothing.
inline constexpr int kSkinPoseRounds = 4;

class SkinPoses {
 public:
  // The poses of every node of `u` that has a skin, read from the source scene (call before
  // convert_skins and convert_animations change the skins and keys).
  SkinPoses(const Converter& c, const MeshUnit& u);
  std::size_t size() const { return poses_.size(); }
  const std::string& name(std::size_t k) const { return poses_[k].name; }
  // The skin influences of the vertices `kept` of primitive `p` (empty when it has no
  // JOINTS_0 and WEIGHTS_0).
  static std::vector<Influences> influences(const Scene& scene, const tinygltf::Primitive& p,
                                            std::span<const std::uint32_t> kept);
  // The positions in pose k of vertices with these influences and unit-frame (baked)
  // positions `base`.
  std::vector<Vec3> posed(std::size_t k, std::span<const Influences> influences,
                          std::span<const Vec3> base) const;

 private:
  struct Pose {
    std::string name;
    std::vector<Mat4> joints;  // unit frame -> posed unit frame, per joint of the skin
  };
  std::vector<Pose> poses_;
};

}  // namespace curvify::convert_detail
