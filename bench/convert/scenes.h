// Benchmark scenes, built in memory from fixed numbers (the same on every run).
#pragma once

#include <string>
#include <vector>

#include "curvify/convert.h"

namespace curvify::bench {

// A flat n x n grid of quads (2n^2 triangles) of side `size` in the plane y = c.y, centred at c,
// with normals and UVs.
struct Grid {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> indices;
};
Grid grid(Vec3 c, double size, int n);

// Scenes (radius 10 in the quality table):
//   floor_far:  a 40 x 40 floor (8 x 8 quads) whose centre is 30 units from the origin
//   floors:     four such floors at 20..50 units in four directions, plus a floor at the origin
//   room:       a 20 x 20 floor, four 4 m walls and 12 boxes of 1..2 units
//   floors8:    eight 20 x 20 floors (8 x 8 quads, a mesh each), 20 and 30 units out along +-x, +-z
//               (the threads benchmark: meshes refine in parallel)
Scene make_scene(const std::string& name);
extern const std::vector<std::string> scene_names;

}  // namespace curvify::bench
