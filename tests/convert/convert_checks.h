// Test support for curvify_convert: building tiny scenes in memory, and checking a converted
// scene against docs/format.md independently of the converter's code (the rule on every
// vertex, the manifold invariants, node isometries, the tolerance on every triangle, closed
// meshes staying closed).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "curvify/convert.h"

namespace curvify::test {

// --- building ---------------------------------------------------------------------------------

struct MeshSpec {
  std::vector<float> positions;        // xyz
  std::vector<float> normals;          // empty or xyz
  std::vector<float> texcoords;        // empty or uv
  std::vector<std::uint32_t> indices;  // empty: non-indexed
  int mode = 4;
  // Morph targets: per target, POSITION deltas and (empty or) NORMAL deltas, xyz per vertex.
  std::vector<std::vector<float>> target_positions, target_normals;
};

// Adds a mesh of one primitive; returns the mesh index.
int add_mesh(Scene& s, const MeshSpec& m);
// Adds a primitive to mesh `mesh`; returns its index in the mesh.
int add_primitive(Scene& s, int mesh, const MeshSpec& m);
// Adds a node; returns its index. Pass parent < 0 to make it a root of scene 0.
int add_node(Scene& s, int mesh, Vec3 t = {}, Quat r = {}, Vec3 scale = {1, 1, 1}, int parent = -1);
// An empty scene with one glTF scene.
Scene empty_scene();
// A closed unit cube centred at c with side `size`: 24 vertices (per-face normals and UVs), 12
// triangles, closed by position.
MeshSpec cube(Vec3 c = {}, double size = 1);
// A closed box centred at c with sides `size`, each face a grid of n x n quads: 6 (n + 1)^2
// vertices (per-face normals and UVs), 12 n^2 triangles, face by face (+x, -x, +y, -y, +z, -z),
// closed by position.
MeshSpec subdivided_box(Vec3 c, Vec3 size, int n);
// A flat grid of n x n quads in the xz plane (y = height), side `size`, centred at c.
MeshSpec grid(Vec3 c, double size, int n);

// --- scenes with the structures of real files ----------------------------------------------

Quat axis_angle(Vec3 axis, double radians);
// Adds an animation that turns `nodes` about z once over a second; returns its index.
int add_rotation_animation(Scene& s, std::initializer_list<int> nodes);
// The shape of a textured vehicle: one body mesh of three primitives (a large one and two small
// ones, each with its own vertices and material, sharing edges by position along the seams) on a
// child of a root node that turns Y-up into Z-up; a wheel mesh instanced by two grandchild nodes
// with a rotation; one animation on the wheels. The body is a closed box of long faces, so that
// refinement cuts its seams into many pieces.
Scene vehicle_scene();

// Morph targets whose deltas are affine functions of the base position, so that the right delta
// of any point of a triangle, and so of every vertex refinement adds, is known exactly: target k
// moves P by position_delta(k).apply(P) and its normal by normal_delta(k).apply(P).
struct AffineDelta {
  Mat4 a;  // upper-left 3x3 and last column used
  Vec3 apply(const Vec3& p) const { return (a * Vec4{p.x, p.y, p.z, 1}).xyz(); }
};
AffineDelta position_delta(int k);
AffineDelta normal_delta(int k);
inline constexpr int kMorphTargets = 8;
// A mesh of three primitives (a closed box split as in vehicle_scene) with kMorphTargets targets
// of POSITION and NORMAL deltas, texture coordinates, and an animation of its weights, on a
// rotated node.
Scene morphing_scene();

// --- checking ---------------------------------------------------------------------------------

struct CheckResult {
  std::size_t vertices = 0, triangles = 0;
  double max_rule_error = 0;  // curved units, the placement rule
  double max_invariant_error = 0;
  double max_deviation = 0;           // source units, recomputed
  std::vector<std::string> failures;  // human-readable, at most a few per kind
};

// Checks a converted scene. `tolerance` (source units) is the refinement tolerance to check
// every triangle against (0: skip). Never throws; failures are listed.
CheckResult check_converted(const Scene& s, double tolerance);

// Boundary edges by position (edges used by exactly one triangle) of every triangle primitive
// of a mesh, after applying `linear` to positions (so a baked copy compares with its source).
std::size_t boundary_edges(const Scene& s, int mesh);

// The deviation (source units) of triangle abc (Euclidean source positions in its porting
// frame) drawn between the given curved points: midpoints against geodesic segments and the
// centroid against the geodesic plane, via the kernel (not the converter).
double drawn_deviation(Geometry g, double radius, const Vec3& a, const Vec3& b, const Vec3& c,
                       const Point4& pa, const Point4& pb, const Point4& pc);

}  // namespace curvify::test
