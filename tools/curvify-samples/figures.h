// Animated content for the samples (figures.cpp): a skinned figure walking a loop and a flag
// waving by morph targets, each with its looping animation.
#pragma once

#include "scene_builder.h"

namespace curvify::samples {

// The loop the walker follows on the floor (y = 0): two straight lanes along x at z = -radius
// (walking +x) and z = +radius (walking -x) between x = -half_length and +half_length, joined by
// half circles (counter-clockwise seen from above); the walk starts at x = start_x on the -z
// lane.
struct WalkLoop {
  double half_length = 5.0;
  double radius = 0.45;
  double start_x = -1.8;
  // A whole number of strides (two steps, one period of the walk cycle) a loop.
  int strides = 19;
  double stride_seconds = 1.0;
  double seconds() const { return strides * stride_seconds; }
};

// A figure of boxes (pelvis, torso, head, thighs, shins, feet, upper arms, forearms; one skinned
// primitive, blended weights at the hips, waist, knees, shoulders and elbows) on the joints
// hips -> spine -> head, hips -> thigh -> shin, spine -> upper arm -> forearm, with the
// animation "walk": the walk cycle (8 LINEAR keys a stride) and the hips along `loop`. Its rest
// pose is its bind pose, standing at the loop's start. Returns the hips joint's node.
int add_walker(SceneBuilder& b, const WalkLoop& loop);

// A flag of 24 x 16 quads hanging from a pole standing at `pole_base` (its plane faces +z),
// with three morph targets (phase-shifted waves with normal deltas) and the animation "wave":
// weights (1 + cos(2 pi t / period + 2 pi k / 3)) / 2 make a wave travel away from the pole,
// 12 LINEAR keys a period, for `periods` periods. Returns the flag's node.
int add_flag(SceneBuilder& b, Vec3d pole_base, double period_seconds, int periods);

}  // namespace curvify::samples
