// Posing the Euclidean fallback of a scene by glTF 2.0's own rules (TRS channels, scale
// included, and linear blend skinning), one animation at a time. The refinement across skinned
// poses (docs/format.md, section 6) and curvify-inspect's check of it pose the fallback the same
// way at the same times, so that what the converter refined is what the inspector measures.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "curvify/kernel.h"
#include "curvify/scene.h"

namespace curvify {

// The most keyframe times an animation contributes to the tolerance over poses (docs/format.md,
// section 6: N = 16).
inline constexpr std::size_t kPosesPerAnimation = 16;

// One pose of the tolerance over poses: animation `animation` alone at `time` seconds.
struct PoseSample {
  int animation = -1;
  double time = 0;
};

// The poses the tolerance holds at: for every animation, its keyframe times (all samplers
// together, sorted, without repeats), and where it has more than `per_animation` of them, that
// many evenly picked (the first and the last included).
std::vector<PoseSample> pose_samples(const Scene& scene, std::size_t per_animation);
// "animations[2] 'Walk' at 0.5 s", for messages and reports.
std::string pose_name(const Scene& scene, const PoseSample& pose);

// The Euclidean local matrix of every node with animation `pose.animation` applied at
// `pose.time` (its translation, rotation and scale channels; other animations are not applied).
std::vector<Mat4> posed_fallback_local_matrices(const Scene& scene, const PoseSample& pose);
// The same composed down the node tree (world = parent * local).
std::vector<Mat4> posed_fallback_world_matrices(const Scene& scene, const PoseSample& pose);

// The skin influences of vertex `i` of a primitive: every JOINTS_n / WEIGHTS_n set (VEC4) in
// order, up to the first set missing either accessor.
struct Influences {
  std::vector<int> joints;
  std::vector<double> weights;
};
Influences vertex_influences(const Scene& scene, const tinygltf::Primitive& p, std::size_t i);

// glTF's joint matrices of a skin, J_j = world[joint j] * inverseBindMatrices[j] (the identity
// where the skin has none), from world matrices such as posed_fallback_world_matrices'. A joint
// or an inverse bind matrix out of range gives the identity (check_scene rejects such files).
std::vector<Mat4> fallback_joint_matrices(const Scene& scene, const tinygltf::Skin& skin,
                                          std::span<const Mat4> world);
// glTF skinning of one point: sum_k w_k J_{joints[k]} x (joints out of range count as zero).
Vec3 skin_point(std::span<const Mat4> joint_matrices, const Influences& influences, const Vec3& x);

}  // namespace curvify
