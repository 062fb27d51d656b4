// What inspect.cpp shares with animated.cpp: the accumulating check, the Euclidean node matrix,
// and the checks of skins and morph targets.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "curvify/curved_space.h"
#include "curvify/inspect.h"

namespace curvify::inspect_detail {

// The Euclidean local matrix of a node (glTF: matrix, else T * R * S).
inline Mat4 euclidean_local(const tinygltf::Node& node) {
  Mat4 m = Mat4::identity();
  if (node.matrix.size() == 16) {
    std::copy(node.matrix.begin(), node.matrix.end(), m.m.begin());
    return m;
  }
  Quat r;
  if (node.rotation.size() == 4)
    r = {node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]};
  const Mat4 rot = rotation(r).m;
  Vec3 s{1, 1, 1};
  if (node.scale.size() == 3) s = {node.scale[0], node.scale[1], node.scale[2]};
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m(row, c) = rot(row, c) * (c == 0 ? s.x : c == 1 ? s.y : s.z);
  if (node.translation.size() == 3) {
    m(0, 3) = node.translation[0];
    m(1, 3) = node.translation[1];
    m(2, 3) = node.translation[2];
  }
  return m;
}

// Accumulates one check over many elements.
class Check {
 public:
  Check(std::string name, std::string description, double limit, std::string unit) {
    result_.name = std::move(name);
    result_.description = std::move(description);
    result_.limit = limit;
    result_.unit = std::move(unit);
  }
  // Records one element's error against its own allowance (the base limit scaled to the
  // element's magnitude); the report keeps the largest error with its place and allowance,
  // among the failing elements if there are any (allowances differ: a passing element may have
  // the larger error, and "worst at" must point at what failed).
  void record(double error, double allowance, const std::function<std::string()>& where) {
    ++result_.checked;
    const bool failed = !(error <= allowance);  // NaN fails
    result_.failures += failed;
    const double e = std::isnan(error) ? std::numeric_limits<double>::infinity() : error;
    if ((failed && !worst_failed_) || (failed == worst_failed_ && e > result_.max_error)) {
      result_.max_error = e;
      result_.limit = allowance;
      result_.worst = where();
      worst_failed_ = failed;
    }
  }
  // An element that fails without an error to measure (e.g. a missing matrix).
  void fail(const std::string& where) {
    ++result_.checked;
    ++result_.failures;
    if (!worst_failed_) result_.worst = where, worst_failed_ = true;
  }
  InspectCheck finish() {
    result_.passed = result_.failures == 0;
    return result_;
  }

 private:
  InspectCheck result_;
  bool worst_failed_ = false;  // result_.worst is a failing element
};

// The checks of docs/format.md sections 4.1 and 8.1 (curved skins and 4D morph targets), for a
// file that has skins or morph targets (none otherwise): skin_isometries, skin_bind_pose,
// skin_rigid_parts, morph_deltas_tangent, morph_targets_exact, morph_tolerance. `float_tolerance`
// as in InspectOptions.
std::vector<InspectCheck> inspect_animated(const Scene& scene, const curved_space::Root& root,
                                           double float_tolerance);

}  // namespace curvify::inspect_detail
