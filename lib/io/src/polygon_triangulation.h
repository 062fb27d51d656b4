// Triangulation of one OBJ polygon (private to curvify_io).
//
// Strictly convex planar polygons are fanned, quads are split in closed form, and every other
// polygon (concave, non-planar, with holes joined by bridges) is projected onto its best-fit
// plane (Newell's normal) and triangulated by CGAL's constrained Delaunay triangulation with
// the inside faces marked by nesting depth. Polygons CGAL cannot triangulate faithfully
// (self-intersecting, or degenerate once projected) fall back to ear clipping (small) or a fan
// (large); both keep the polygon's vector area, so no area is ever dropped.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace curvify::detail {

using Point3 = std::array<double, 3>;

enum class PolygonMethod {
  fan,                   // strictly convex and planar: fan from corner 0
  quad_split,            // a quad split along the valid (concave) or Delaunay (non-planar) diagonal
  constrained_delaunay,  // CGAL constrained Delaunay triangulation of the projected polygon
  ear_clipping_fallback,  // self-intersecting or degenerate: ear clipping, with a warning
  fan_fallback,           // self-intersecting or degenerate and too large to ear-clip: a fan
};

// Why a polygon fell back (for the reader's warning); none when the method is not a fallback.
enum class FallbackReason { none, degenerate, self_intersecting };

struct PolygonTriangulation {
  PolygonMethod method = PolygonMethod::fan;
  FallbackReason reason = FallbackReason::none;
};

// The largest polygon ear clipping is tried on (it is quadratic or worse); bigger fallbacks
// are fanned.
inline constexpr std::size_t max_ear_clipping_corners = 256;

// Triangulates the polygon whose corners are `corners` (at least 3, in order, possibly
// non-planar, with repeated corners) and appends its triangles to `triangles` as triples of
// corner positions (0 .. corners.size()-1), oriented like the polygon (counter-clockwise seen
// from the side its Newell normal points to). Simple polygons give corners.size()-2 triangles;
// polygons that touch themselves may give fewer when repeated corners are merged, and the
// triangles still cover the polygon's area. Memory is linear in the corner count.
PolygonTriangulation triangulate_polygon(std::span<const Point3> corners,
                                         std::vector<std::uint32_t>& triangles);

// Newell's normal of the polygon: twice its vector area (zero for degenerate polygons).
Point3 newell_normal(std::span<const Point3> corners);

}  // namespace curvify::detail
