// Polygon triangulation for the OBJ reader. All CGAL includes of curvify live in this file:
// CGAL costs ~40 s and ~1.4 GB of compiler memory per translation unit.
//
// Method (see polygon_triangulation.h):
// - the best-fit plane is given by Newell's normal (M. E. Newell; Sutherland, Sproull and
//   Schumacker, "A characterization of ten hidden-surface algorithms", 1974), which is also
//   twice the polygon's vector area, so the projection never flips the polygon;
// - strictly convex planar polygons are fanned; quads are split along the valid diagonal
//   (concave), or the Delaunay diagonal of the projection (non-planar), which is what the
//   constrained Delaunay triangulation would pick;
// - anything else is a CGAL Constrained_Delaunay_triangulation_2 of the projected boundary;
//   inside faces are those of odd nesting depth (the flood fill of CGAL's "polygon_triangulation"
//   example), which also handles holes joined to the boundary by a doubled bridge edge;
// - the result is accepted only when its area equals the polygon's shoelace area; otherwise
//   (self-intersections, overlaps, corners that coincide once projected) we ear-clip or fan.
//   Every triangulation by diagonals has the polygon's vector area, so no area is dropped.
#include "polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace curvify::detail {
namespace {

using Point2 = std::array<double, 2>;

Point3 sub(const Point3& a, const Point3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const Point3& a, const Point3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double cross2(const Point2& a, const Point2& b, const Point2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

// Relative tolerances. Corners are read as floats (~6e-8 relative), so a polygon is planar
// when no corner is further than 1e-5 of its size from the best-fit plane.
constexpr double planar_tolerance = 1e-5;
constexpr double degenerate_area_tolerance = 1e-12;  // |Newell normal| against size^2
constexpr double area_match_tolerance = 1e-7;        // triangulated against shoelace area

// The polygon's best-fit plane: origin at the centroid, (u, w, normal) right-handed, so the
// polygon is counter-clockwise in (u, w).
struct Plane {
  Point3 origin{};
  Point3 u{}, w{}, normal{};
  double size = 0;      // bounding-box diagonal
  double flatness = 0;  // largest distance of a corner from the plane
};

// Returns false when the polygon has no plane (all corners collinear, coincident, or its
// vector area vanishes, as for a symmetric figure eight).
bool fit_plane(std::span<const Point3> corners, Plane& plane) {
  const std::size_t n = corners.size();
  Point3 lo = corners[0], hi = corners[0], sum{};
  for (const Point3& p : corners) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
      sum[c] += p[c];
    }
  }
  plane.origin = {sum[0] / double(n), sum[1] / double(n), sum[2] / double(n)};
  const Point3 extent = sub(hi, lo);
  plane.size = std::sqrt(dot(extent, extent));
  if (!(plane.size > 0) || !std::isfinite(plane.size)) return false;

  Point3 normal{};
  for (std::size_t i = 0; i < n; ++i) {
    const Point3 a = sub(corners[i], plane.origin);
    const Point3 b = sub(corners[i + 1 == n ? 0 : i + 1], plane.origin);
    const Point3 c = cross(a, b);
    for (int k = 0; k < 3; ++k) normal[k] += c[k];
  }
  const double normal_length = std::sqrt(dot(normal, normal));
  if (!(normal_length > degenerate_area_tolerance * plane.size * plane.size)) return false;
  for (int k = 0; k < 3; ++k) plane.normal[k] = normal[k] / normal_length;

  // u: perpendicular to the normal, built from the axis least aligned with it.
  const Point3& m = plane.normal;
  const Point3 axis = (std::abs(m[0]) <= std::abs(m[1]) && std::abs(m[0]) <= std::abs(m[2]))
                          ? Point3{1, 0, 0}
                      : std::abs(m[1]) <= std::abs(m[2]) ? Point3{0, 1, 0}
                                                         : Point3{0, 0, 1};
  Point3 u = cross(axis, m);
  const double u_length = std::sqrt(dot(u, u));
  for (int k = 0; k < 3; ++k) u[k] /= u_length;
  plane.u = u;
  plane.w = cross(m, u);

  plane.flatness = 0;
  for (const Point3& p : corners) {
    plane.flatness = std::max(plane.flatness, std::abs(dot(sub(p, plane.origin), m)));
  }
  return true;
}

void project(std::span<const Point3> corners, const Plane& plane, std::vector<Point2>& out) {
  out.resize(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Point3 d = sub(corners[i], plane.origin);
    out[i] = {dot(d, plane.u), dot(d, plane.w)};
  }
}

// Twice the signed area of the projected polygon (positive: counter-clockwise).
double shoelace(const std::vector<Point2>& q) {
  double twice_area = 0;
  for (std::size_t i = 0, n = q.size(); i < n; ++i) {
    const Point2& a = q[i];
    const Point2& b = q[i + 1 == n ? 0 : i + 1];
    twice_area += a[0] * b[1] - b[0] * a[1];
  }
  return twice_area;
}

// Turn at corner i, scaled by its edges: > 0 left (convex), < 0 right (reflex).
double turn(const std::vector<Point2>& q, std::size_t i) {
  const std::size_t n = q.size();
  const Point2& a = q[i == 0 ? n - 1 : i - 1];
  const Point2& b = q[i];
  const Point2& c = q[i + 1 == n ? 0 : i + 1];
  const double ab[2] = {b[0] - a[0], b[1] - a[1]}, bc[2] = {c[0] - b[0], c[1] - b[1]};
  const double scale = std::sqrt((ab[0] * ab[0] + ab[1] * ab[1]) * (bc[0] * bc[0] + bc[1] * bc[1]));
  return scale > 0 ? (ab[0] * bc[1] - ab[1] * bc[0]) / scale : 0;
}

// Strictly convex (every turn to the left, by more than rounding) and turning once around.
bool strictly_convex(const std::vector<Point2>& q) {
  constexpr double min_turn = 1e-9;  // sine of the smallest accepted turn
  const std::size_t n = q.size();
  double turning = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(turn(q, i) > min_turn)) return false;
    if (n > 4) {  // a quad with four left turns cannot wind twice; a pentagram can
      const Point2& a = q[i == 0 ? n - 1 : i - 1];
      const Point2& b = q[i];
      const Point2& c = q[i + 1 == n ? 0 : i + 1];
      const Point2 e1{b[0] - a[0], b[1] - a[1]}, e2{c[0] - b[0], c[1] - b[1]};
      turning += std::atan2(e1[0] * e2[1] - e1[1] * e2[0], e1[0] * e2[0] + e1[1] * e2[1]);
    }
  }
  return n <= 4 || std::abs(turning - 2 * std::numbers::pi) < 1.0;
}

void emit(std::vector<std::uint32_t>& triangles, std::size_t a, std::size_t b, std::size_t c) {
  triangles.push_back(std::uint32_t(a));
  triangles.push_back(std::uint32_t(b));
  triangles.push_back(std::uint32_t(c));
}

void fan(std::size_t n, std::vector<std::uint32_t>& triangles) {
  triangles.reserve(triangles.size() + 3 * (n - 2));
  for (std::size_t i = 1; i + 1 < n; ++i) emit(triangles, 0, i, i + 1);
}

// A quad: diagonal 0-2 is valid when corners 1 and 3 turn left, diagonal 1-3 when 0 and 2 do.
// When both are valid (convex but not planar) we take the Delaunay one of the projection.
bool split_quad(const std::vector<Point2>& q, std::vector<std::uint32_t>& triangles) {
  constexpr double min_turn = 1e-12;
  const bool diagonal_02 = turn(q, 1) > min_turn && turn(q, 3) > min_turn;
  const bool diagonal_13 = turn(q, 0) > min_turn && turn(q, 2) > min_turn;
  if (!diagonal_02 && !diagonal_13) return false;
  bool use_02 = diagonal_02;
  if (diagonal_02 && diagonal_13) {
    // Corner 3 inside the circle through 0, 1, 2 means 0-2 is not Delaunay.
    const Point2& d = q[3];
    double m[3][3];
    for (int r = 0; r < 3; ++r) {
      const double x = q[r][0] - d[0], y = q[r][1] - d[1];
      m[r][0] = x;
      m[r][1] = y;
      m[r][2] = x * x + y * y;
    }
    const double in_circle = m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2]) -
                             m[1][0] * (m[0][1] * m[2][2] - m[2][1] * m[0][2]) +
                             m[2][0] * (m[0][1] * m[1][2] - m[1][1] * m[0][2]);
    use_02 = in_circle <= 0;
  }
  if (use_02) {
    emit(triangles, 0, 1, 2);
    emit(triangles, 0, 2, 3);
  } else {
    emit(triangles, 1, 2, 3);
    emit(triangles, 1, 3, 0);
  }
  return true;
}

// ---- CGAL constrained Delaunay triangulation ----------------------------------------------

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int nesting = -1;  // constrained edges crossed from the outside; odd = inside
};
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Crossing constraints throw instead of inserting constructed (unattributed) vertices.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<
    Kernel, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

// Floods the region of `start` (bounded by constrained edges) with `nesting`, queueing the
// constrained edges that lead out of it.
void flood(Cdt::Face_handle start, int nesting, std::vector<Cdt::Face_handle>& stack,
           std::vector<Cdt::Edge>& border) {
  if (start->info().nesting != -1) return;
  start->info().nesting = nesting;
  stack.push_back(start);
  while (!stack.empty()) {
    const Cdt::Face_handle face = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const Cdt::Face_handle next = face->neighbor(i);
      if (next->info().nesting != -1) continue;
      if (face->is_constrained(i)) {
        border.emplace_back(face, i);
      } else {
        next->info().nesting = nesting;
        stack.push_back(next);
      }
    }
  }
}

enum class CdtResult { ok, degenerate, self_intersecting };

CdtResult constrained_delaunay(std::span<const Point3> corners, const std::vector<Point2>& q,
                               double polygon_area, std::vector<std::uint32_t>& triangles) {
  const std::size_t n = corners.size();
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(n);
  Cdt::Face_handle hint;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t before = cdt.number_of_vertices();
    const Cdt::Vertex_handle v = cdt.insert(Cdt::Point(q[i][0], q[i][1]), hint);
    if (cdt.number_of_vertices() > before) {
      v->info() = std::uint32_t(i);
    } else if (corners[v->info()] != corners[i]) {
      return CdtResult::degenerate;  // two different corners project onto one point
    }
    handles[i] = v;
    hint = v->face();
  }
  if (cdt.dimension() < 2) return CdtResult::degenerate;
  try {
    for (std::size_t i = 0; i < n; ++i) {
      const Cdt::Vertex_handle a = handles[i], b = handles[i + 1 == n ? 0 : i + 1];
      if (a != b) cdt.insert_constraint(a, b);
    }
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    return CdtResult::self_intersecting;
  }

  std::vector<Cdt::Face_handle> stack;
  std::vector<Cdt::Edge> border;
  flood(cdt.infinite_face(), 0, stack, border);
  while (!border.empty()) {
    const Cdt::Edge edge = border.back();
    border.pop_back();
    flood(edge.first->neighbor(edge.second), edge.first->info().nesting + 1, stack, border);
  }

  const std::size_t first = triangles.size();
  double covered = 0;
  for (const Cdt::Face_handle face : cdt.finite_face_handles()) {
    if (face->info().nesting % 2 != 1) continue;
    const std::uint32_t a = face->vertex(0)->info(), b = face->vertex(1)->info(),
                        c = face->vertex(2)->info();
    covered += cross2(q[a], q[b], q[c]);
    emit(triangles, a, b, c);
  }
  if (std::abs(covered - polygon_area) > area_match_tolerance * polygon_area) {
    triangles.resize(first);  // overlapping loops: parity does not give the polygon's area
    return CdtResult::self_intersecting;
  }
  return CdtResult::ok;
}

// ---- fallbacks ----------------------------------------------------------------------------

// Ear clipping that always finishes: a proper ear (convex, no other corner inside) when there
// is one, else the most convex corner, else any. Each clip removes a triangle by a diagonal,
// so the triangles keep the polygon's vector area whatever the polygon's shape.
void ear_clip(const std::vector<Point2>& q, std::vector<std::uint32_t>& triangles) {
  std::vector<std::uint32_t> ring(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) ring[i] = std::uint32_t(i);
  auto inside = [&](const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
    return cross2(a, b, p) > 0 && cross2(b, c, p) > 0 && cross2(c, a, p) > 0;
  };
  std::size_t start = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t chosen = m, most_convex = m;
    double best_turn = 0;
    for (std::size_t step = 0; step < m && chosen == m; ++step) {
      const std::size_t k = (start + step) % m;
      const Point2& a = q[ring[(k + m - 1) % m]];
      const Point2& b = q[ring[k]];
      const Point2& c = q[ring[(k + 1) % m]];
      const double t = cross2(a, b, c);
      if (!(t > 0)) continue;
      if (t > best_turn) best_turn = t, most_convex = k;
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const Point2& p = q[ring[j]];
        if (p == a || p == b || p == c) continue;
        empty = !inside(p, a, b, c);
      }
      if (empty) chosen = k;
    }
    if (chosen == m) chosen = most_convex != m ? most_convex : start % m;
    emit(triangles, ring[(chosen + m - 1) % m], ring[chosen], ring[(chosen + 1) % m]);
    ring.erase(ring.begin() + std::ptrdiff_t(chosen));
    start = chosen == 0 ? 0 : chosen - 1;
  }
  emit(triangles, ring[0], ring[1], ring[2]);
}

PolygonTriangulation fall_back(FallbackReason reason, const std::vector<Point2>* projected,
                               std::size_t n, std::vector<std::uint32_t>& triangles) {
  if (projected != nullptr && n <= max_ear_clipping_corners) {
    ear_clip(*projected, triangles);
    return {PolygonMethod::ear_clipping_fallback, reason};
  }
  fan(n, triangles);
  return {PolygonMethod::fan_fallback, reason};
}

}  // namespace

Point3 newell_normal(std::span<const Point3> corners) {
  Point3 normal{};
  const std::size_t n = corners.size();
  if (n == 0) return normal;
  const Point3 origin = corners[0];
  for (std::size_t i = 0; i < n; ++i) {
    const Point3 c = cross(sub(corners[i], origin), sub(corners[i + 1 == n ? 0 : i + 1], origin));
    for (int k = 0; k < 3; ++k) normal[k] += c[k];
  }
  return normal;
}

PolygonTriangulation triangulate_polygon(std::span<const Point3> corners,
                                         std::vector<std::uint32_t>& triangles) {
  const std::size_t n = corners.size();
  if (n < 3) return {PolygonMethod::fan, FallbackReason::degenerate};
  if (n == 3) {
    emit(triangles, 0, 1, 2);
    return {PolygonMethod::fan, FallbackReason::none};
  }
  Plane plane;
  if (!fit_plane(corners, plane))
    return fall_back(FallbackReason::degenerate, nullptr, n, triangles);

  // Reused between calls: most polygons are small and the reader calls this per face.
  thread_local std::vector<Point2> projected;
  struct ReleaseLarge {
    std::vector<Point2>& v;
    ~ReleaseLarge() {
      if (v.capacity() > 4096) std::vector<Point2>().swap(v);
    }
  } release_large{projected};
  project(corners, plane, projected);
  const bool planar = plane.flatness <= planar_tolerance * plane.size;
  if (planar && strictly_convex(projected)) {
    fan(n, triangles);
    return {PolygonMethod::fan, FallbackReason::none};
  }
  if (n == 4) {
    if (split_quad(projected, triangles)) return {PolygonMethod::quad_split, FallbackReason::none};
    bool repeated = false;
    for (std::size_t i = 0; i < n; ++i) repeated = repeated || corners[i] == corners[(i + 1) % n];
    return fall_back(repeated ? FallbackReason::degenerate : FallbackReason::self_intersecting,
                     &projected, n, triangles);
  }
  const double area = shoelace(projected);
  switch (constrained_delaunay(corners, projected, area, triangles)) {
    case CdtResult::ok:
      return {PolygonMethod::constrained_delaunay, FallbackReason::none};
    case CdtResult::degenerate:
      return fall_back(FallbackReason::degenerate, &projected, n, triangles);
    case CdtResult::self_intersecting:
      break;
  }
  return fall_back(FallbackReason::self_intersecting, &projected, n, triangles);
}

}  // namespace curvify::detail
