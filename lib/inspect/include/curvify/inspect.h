// curvify inspect: checks a curved-space scene against the rules of docs/format.md and
// measures how much the conversion distorts it. Used by the curvify-inspect tool, by tests
// and by pipelines that gate converted assets before they ship.
#pragma once

#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "curvify/kernel.h"
#include "curvify/scene.h"

namespace curvify {

// One rule of docs/format.md checked on every element it applies to.
struct InspectCheck {
  std::string name;         // e.g. "points_on_manifold"
  std::string description;  // one line: what the rule is
  bool passed = true;
  std::size_t checked = 0;   // elements looked at
  std::size_t failures = 0;  // elements that broke the rule
  double max_error = 0;      // largest error seen, in `unit`
  double limit = 0;          // the allowance an element may use, in `unit`
  std::string unit;          // "", "source units", "degrees"
  std::string worst;  // where the largest error is, e.g. "mesh 3 (Duck), primitive 0, vertex 17"
};

// How lengths and angles of the refined mesh differ between Euclidean and curved space.
struct Distortion {
  std::size_t triangles = 0, edges = 0;
  double max_deviation = 0, mean_deviation = 0;  // source units (math.md deviation measure)
  double min_length_ratio = 1, max_length_ratio = 1, mean_length_ratio = 1;  // curved / Euclidean
  double max_angle_change = 0, mean_angle_change = 0;  // degrees, triangle corners
};

// Everything inspect_scene found about one file: what the root extension declares, element
// counts, every check of docs/format.md, and the distortion of the refined meshes.
struct InspectReport {
  std::string file;
  Geometry geometry = Geometry::euclidean;
  double radius = 0;
  std::string placement;  // "object" or "world"
  std::string mapping;
  int version = 1;        // docs/format.md version (the root's "version"; absent: 1)
  double tolerance = -1;  // < 0: the file declares none
  std::map<std::string, std::size_t> counts;  // nodes, meshes, primitives, triangles, ...
  std::vector<std::string> extensions_used;
  std::vector<InspectCheck> checks;
  Distortion distortion;

  // True when every check passed (the tool's exit code 0).
  bool passed() const;
};

// How strict inspect_scene is.
struct InspectOptions {
  // Float32 allowance for the manifold and placement checks, relative to the magnitude of the
  // stored coordinates (stored data is float32: ~6e-8 relative; the default leaves headroom
  // for the double-to-float rounding of several coordinates).
  double float_tolerance = 4e-6;
  // The Euclidean file the scene was converted from (may be null). With it, the check
  // closed_meshes runs: every node whose input mesh is closed (every welded edge shared by
  // two triangles) must draw a closed mesh in the converted scene. Nodes are matched by index
  // (the converter keeps node indices; nodes it adds come after them).
  const Scene* reference = nullptr;
};

// Welded connectivity of triangle lists (the inspector's closed_meshes check), from an OpenMesh
// TriMesh of the manifold part: vertices welded by exact position across lists, faces OpenMesh
// accepts (manifold), the rest (non-manifold, repeated vertex, duplicate), and the boundary
// edges by position (edges of exactly one face, counting every face). A closed mesh has
// boundary_edges == 0. (The refiner keeps its own flat arrays: a general-purpose half-edge
// split costs about 2.5 us an edge, too slow for its million triangles a second.)
struct TriangleList {
  std::span<const Vec3> positions;
  std::span<const std::uint32_t> indices;  // 3 a triangle
};
struct Connectivity {
  std::size_t vertices = 0, faces = 0;
  std::size_t manifold_faces = 0, nonmanifold_faces = 0, degenerate_faces = 0;
  std::size_t boundary_edges = 0;
  bool closed() const { return faces > 0 && boundary_edges == 0; }
};
Connectivity analyze_connectivity(std::span<const TriangleList> lists);

// Checks `scene` (read by curvify::read_scene). Throws Error when it is not a curved-space
// file (no CURVIFY_curved_space root extension, or an unknown geometry/mapping); every rule
// that fails is reported in the checks, not thrown.
InspectReport inspect_scene(const Scene& scene, const InspectOptions& options = {});

// The report as one JSON object (for --json; keys documented in docs/cli.md).
std::string report_to_json(const InspectReport& report);
// The report as a short human-readable text table.
std::string report_to_text(const InspectReport& report);

}  // namespace curvify
