// curvify convert: turns a Euclidean scene into a curved-space scene in place, following
// docs/format.md (the CURVIFY_curved_space extension) and docs/math.md.
//
// Stages, in order (each in its own source file):
//   placement.cpp   node scale baked into meshes (object) or world transforms baked and the
//                   hierarchy flattened (world); nodes become isometries; skins.cpp and
//                   animations.cpp adjust skins and animations to the placed nodes
//   refine/         adaptive refinement (a face array with neighbour links, shared edges in a
//                   map; refiner.h lists its rooms); uniform.cpp and lines.cpp for the uniform
//                   mode and line primitives
//   attributes.cpp  attributes of new vertices (linear, renormalized, joints merged)
//   meshes.cpp      per placed mesh: bake, refine, certify the tolerance on what is written
//   port.cpp        _POSITION4D/_NORMAL4D/_TANGENT4D and per-primitive frames
//   extras.cpp      cameras, lights, the root extension object (through curvify/curved_space.h)
// convert.cpp runs them. The library never prints: warnings go to ConvertOptions::warn.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "curvify/curved_space.h"
#include "curvify/kernel.h"
#include "curvify/scene.h"

namespace curvify {

// Adaptive: split edges where the deviation (math.md, "Adaptive refinement") exceeds the
// tolerance. Compact: adaptive, then take out the vertices inside input triangles that the
// tolerance does not need, by retriangulating their ring or merging them with a neighbour
// that moves (fewer triangles for about 4.5 to 6 times the time; lines as adaptive).
// Uniform: split every edge of a mesh into the same number of parts, the smallest that meets
// the tolerance (the baseline of bench/convert). None: port only.
enum class Refine { adaptive, compact, uniform, none };

// Names as on the command line; parse_refine returns nullopt for any other string (Placement
// and its names are the format's, curvify/curved_space.h).
std::string_view refine_name(Refine r);  // "adaptive", "compact", "uniform", "none"
std::optional<Refine> parse_refine(std::string_view name);

// What convert_scene does; the defaults are the curvify tool's.
struct ConvertOptions {
  Geometry geometry = Geometry::hyperbolic;
  // The curvature radius R in source units. When unset, R is chosen so that the scene's
  // farthest vertex lies at curved distance fit_distance (default 1) from the origin.
  // Euclidean geometry without either uses R = 1. At most one of the two may be set.
  std::optional<double> radius;
  std::optional<double> fit_distance;
  Placement placement = Placement::object;
  Refine refine = Refine::adaptive;
  // Largest deviation of a drawn triangle or segment from its ideal surface, in source units.
  // Default: kDefaultRelativeTolerance times the diagonal of the scene's world bounding box.
  std::optional<double> tolerance;
  // Largest geodesic length of an output edge, in source units (curved distance times R).
  std::optional<double> max_edge;
  // Refinement stops with an Error once the scene would exceed this many triangles.
  std::size_t max_triangles = 50'000'000;
  // A memory budget in bytes (0 = none). Refinement stops with an Error once the scene would
  // exceed max_memory / kBytesPerOutputTriangle triangles (when that is below max_triangles):
  // the converter's memory grows with its output, and an estimate stops it before the
  // allocations do. The reader's budget is ReadOptions::max_bytes (the command line sets both).
  std::uint64_t max_memory = 0;
  // A directional light becomes a point light this far (source units) from the world origin,
  // in the direction the light comes from. 0 = automatic: twice the distance of the scene's
  // farthest vertex from the origin (R when the scene has no extent), kept below 0.9 times
  // the injective radius in elliptic (pi/2 R) and spherical (pi R) space.
  double directional_light_distance = 0;
  // Threads of this conversion (curvify/parallel.h): 1 runs on the calling thread, 0 uses every
  // core. Meshes refine in parallel, and large primitives port and interpolate in pieces; the
  // output is the same for every count. A refinement that fails a triangle cap may hold up to
  // `threads` meshes' refinements at once before it stops.
  unsigned threads = 1;
  // Triangle primitives written in GPU order: triangles in meshoptimizer's vertex-cache order,
  // the same drawing from fewer vertex-shader runs.
  bool gpu_order = true;
  WarningSink warn;  // may be empty
};

inline constexpr double kDefaultRelativeTolerance = 1e-3;

// Peak memory of a conversion per output triangle, for ConvertOptions::max_memory: measured
// 330 bytes of resident memory per output vertex at 1.99 triangles per vertex when refining
// floor_far to 1.5 M triangles, reading and writing included. Adaptive refinement now peaks at
// 233 (docs/benchmarks.md, "Memory"); the figure stays until the budget is measured again in
// every refinement mode (compact peaks at 491 bytes an output vertex, holding the adaptive
// result it merges).
inline constexpr std::uint64_t kBytesPerOutputTriangle = 165;

// The triangle cap that ConvertOptions::max_memory implies (SIZE_MAX for no budget).
std::size_t memory_triangle_cap(std::uint64_t max_memory);

// What convert_scene did, for reports and tests.
struct ConvertReport {
  // Triangles and line segments of all meshes of the document, before and after (meshes
  // duplicated by scale baking or world placement count once per copy).
  std::size_t triangles_in = 0, triangles_out = 0;
  std::size_t segments_in = 0, segments_out = 0;
  std::size_t vertices_in = 0, vertices_out = 0;
  // The largest deviation of an output triangle or segment, in source units, as measured by
  // the refinement (math.md samples); nullopt when nothing was refined (Refine::none).
  std::optional<double> max_deviation;
  // The tolerance over poses (docs/format.md, section 6): of the morph targets at weight 1 and
  // the sampled skinned poses that refinement held the tolerance at, the one whose largest
  // triangle deviation (source units) is the largest; nullopt without such poses.
  std::optional<double> worst_pose_deviation;
  std::string worst_pose;  // e.g. "nodes[3] 'Fox', animations[1] 'Walk' at 0.5 s"
  double radius = 0;       // R used, source units
  double tolerance = 0;    // tolerance used, source units (0 with Refine::none)
  // The largest curved distance of a vertex from the origin (curved units).
  double max_curved_distance = 0;
  std::size_t warnings = 0;
};

// Converts `scene` in place: afterwards it carries the CURVIFY_curved_space extension and
// still is a valid Euclidean glTF scene (docs/format.md). Throws curvify::Error, naming the
// file (scene.source) and the element, for an invalid scene or options, or when refinement
// would pass options.max_triangles or the triangles that options.max_memory allows (the
// message then names that limit).
ConvertReport convert_scene(Scene& scene, const ConvertOptions& options);

// ---------------------------------------------------------------------------------------------
// Building blocks, exposed for tests and benchmarks. Positions here are Euclidean, in source
// units; `radius` converts them to curved units.

// (The deviation measures, segment_deviation and triangle_deviation, are the kernel's.)

// A vertex made by refinement: position = p[0] + w1 (p[1] - p[0]) + w2 (p[2] - p[0]) in double,
// rounded to float; other attributes interpolate with weights (1 - w1 - w2, w1, w2). Parents are
// indices of earlier vertices of the same output (original vertices first).
struct VertexRecipe {
  std::uint32_t parent[3] = {0, 0, 0};
  double w1 = 0, w2 = 0;
};

// Blends positions by a recipe (the one formula refinement and attribute output share).
Vec3 blend_position(const Vec3& p0, const Vec3& p1, const Vec3& p2, double w1, double w2);

// The limits refine_triangles and refine_lines work to.
struct RefineParams {
  Geometry geometry = Geometry::hyperbolic;
  double radius = 1;                                                    // source units
  double tolerance = 1e-3;                                              // source units, > 0
  double max_edge = std::numeric_limits<double>::infinity();            // source units
  std::size_t max_triangles = std::numeric_limits<std::size_t>::max();  // for all patches
  // Adaptive mode: a triangle with the vertices of an earlier one (a copy, a reversed copy)
  // takes that triangle's refinement. False refines it like any face, through the shared-edge
  // path (for tests of that path).
  bool follow_duplicates = true;
};

// One triangle list to refine: `positions` (float values held in double, source units) and
// `indices` (3 a triangle, into positions).
struct Patch {
  std::span<const Vec3> positions;
  std::span<const std::uint32_t> indices;
};

// The refinement of one Patch.
struct RefinedPatch {
  std::vector<std::uint32_t> indices;      // 3 a triangle, into original + new vertices
  std::vector<VertexRecipe> new_vertices;  // vertex positions.size() + k is new_vertices[k]
  std::vector<Vec3> new_positions;         // their positions (blend_position, float values)
};

// The output of refine_triangles: one RefinedPatch per input patch, in order.
struct RefineResult {
  std::vector<RefinedPatch> patches;
  double max_deviation = 0;                 // source units, over every output triangle
  std::size_t precision_limited_edges = 0;  // edges that float32 could not split further
  // What the input held besides a plain 2-manifold (all refined, none dropped).
  std::size_t nonmanifold_edges = 0;  // welded edges with 3 or more faces
  std::size_t degenerate_faces = 0;   // a welded vertex repeated
  std::size_t duplicate_faces = 0;    // the vertices of an earlier face (copies, reversed copies)
  // Refine::compact: vertices taken out by retriangulating their ring, and vertices merged with
  // a neighbour that moved (an edge collapse to a new point).
  std::size_t removed_vertices = 0, merged_vertices = 0;
};

// Refines triangle patches that form one surface (welded by exact position across patches, so
// that a seam between patches, e.g. two materials, gets the same splits on both sides).
// Adaptive mode splits edges until every triangle meets the tolerance and max_edge; uniform
// mode splits every edge into n parts, n the smallest that does. A triangle keeps its patch and
// its orientation; faces are output in the order of the faces they came from. Throws Error
// (message without a file name) when the triangle count would pass max_triangles.
RefineResult refine_triangles(std::span<const Patch> patches, const RefineParams& params,
                              Refine mode);

// Line segments: `indices` holds pairs (LINES) or a sequence (LINE_STRIP, LINE_LOOP; the loop's
// closing segment included). Every segment is split until it meets the tolerance and max_edge.
struct RefinedLines {
  std::vector<std::uint32_t> indices;  // in the same mode as the input
  std::vector<VertexRecipe> new_vertices;
  std::vector<Vec3> new_positions;
  double max_deviation = 0;  // source units
};
RefinedLines refine_lines(std::span<const Vec3> positions, std::span<const std::uint32_t> indices,
                          int mode, const RefineParams& params, Refine refine);

}  // namespace curvify
