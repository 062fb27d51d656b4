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

}  // namespace curvify::curved_space
