// Animation sampling that curved_pose.cpp (the curved pose) and fallback_pose.cpp (the
// Euclidean fallback's pose) share.
#pragma once

#include <vector>

#include "curvify/kernel.h"
#include "curvify/scene.h"

namespace curvify::curved_space {

// Linear, step or cubic-spline sampling of one animation sampler at time t (glTF 2.0 rules);
// `components` values per key (3 translation or scale, 4 rotation, the target count for morph
// weights). Rotations are slerped when `rotation` and normalized by the caller.
std::vector<double> sample_values(const Scene& scene, const tinygltf::AnimationSampler& s, double t,
                                  int components, bool rotation);

// World matrices from local ones down the node tree (world = parent * local; a node in a cycle
// or with two parents takes its first parent, as the readers' checks allow).
std::vector<Mat4> world_matrices(const std::vector<tinygltf::Node>& nodes,
                                 const std::vector<Mat4>& local);

}  // namespace curvify::curved_space
