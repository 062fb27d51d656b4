// Adaptive refinement of triangle patches (math.md, "Adaptive refinement"): the Refiner class,
// its face record and constants. Its methods live in rooms by what they do:
//   build.cpp     welding by position, faces, neighbours, shared edges (the constructor)
//   cut.cpp       where to cut an edge (split_fraction, cut_at, choose_cut)
//   edit.cpp      the mesh edits: split, bisect_shared, flip, relink, shared-edge links
//   adaptive.cpp  process (what to do with one face) and the round loop (run)
//   compact.cpp   Refine::compact: vertex removal and edge collapse
//   output.cpp    the refined faces back as patches (followers, grouping, recipes)
// Methods followed: longest-edge bisection (Rivara 1984, "Algorithms for refining triangular grids
// suitable for adaptive and multigrid techniques"), conforming by splitting each welded edge in
// every face that holds it; vertex removal and edge collapse after Hoppe et al. 1993, "Mesh
// optimization", with every new face measured against the tolerance.
//
// Connectivity is by welded position, so UV and normal seams do not open. Every split cuts
// one welded edge in every face that shares it, so there are never T-junctions; a new vertex
// takes a point of the Euclidean edge (it lies on the ideal surface; the midpoint or, where the
// edge needs an odd number of pieces, the point that leaves whole pieces, see split_fraction)
// and one attribute vertex (a "wedge") per distinct pair of corner wedges, so seams stay seams.
// A wedge on an input edge blends the two wedges at the ends of the cut piece; a wedge inside an
// input triangle blends that triangle's three corners by its barycentric coordinates, so that no
// other wedge depends on it (Refine::compact may take it out again, remove_vertices).
//
// The surface is kept as a face array with neighbour links across each edge (a face-based
// half-edge structure, all in flat arrays: a bisection touches the two faces of the edge and
// their neighbours, nothing is hashed). Edges that are not shared by exactly two faces in a
// plain way - non-manifold edges, edges of degenerate faces (a repeated welded vertex), edges
// of a triangle that also appears reversed or twice - are "shared" edges, kept in a map from
// the welded edge to all its faces, and bisected in all of them at once. No face is dropped.
// (An OpenMesh TriMesh held the manifold part in a first version; its general-purpose split
// costs about 2.5 us an edge on the development machine, too slow for a million output
// triangles a second, so OpenMesh now serves the connectivity analysis in connectivity.cpp.)
//
// A face is split at its most deviating failing edge (midpoint deviation from the geodesic
// segment, or geodesic length over max_edge), edges of its input triangle before inner ones
// (an inner edge may still be flipped away once the outer ones are cut); when every edge
// passes but the centroid is too far from the geodesic plane, at its longest edge. Where an
// edge is cut is chosen by measuring the pieces (choose_cut); their deviations are kept, so
// the pieces are not measured again. Before a split, a face across the edge whose
// longer edge fails is split there first (split_across_first), and an edge between two faces
// of one input triangle may be flipped instead (flip). Faces are measured in rounds (breadth
// first: a depth-first order can spiral into ever smaller similar triangles around a fixed
// point), and faces a split or flip touches are measured again, so every output face was
// measured after its last change.
//
// Refine::compact then takes out vertices inside input triangles that the tolerance does not
// need (remove_vertices): bisection places vertices one edge at a time, and conformity splits
// leave some where their neighbours would do. A removal retriangulates the vertex's ring; where
// none meets the tolerance, the vertex may instead merge with a neighbour that moves to a new
// place (collapse_edge). Every new edge and face is measured, so the output still meets the
// tolerance everywhere; the input triangles' edges are never touched, so the result stays
// conforming and closed meshes closed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include "../convert_internal.h"

namespace curvify::refine_detail {

using convert_detail::DeviationContext;
using convert_detail::edge_key;

constexpr std::uint32_t kBoundary = UINT32_MAX;    // no face across the edge
constexpr std::uint32_t kShared = UINT32_MAX - 1;  // see Refiner::shared_
constexpr std::uint32_t kZero = UINT32_MAX - 2;    // a zero-length edge (repeated vertex)

// split_across_first: "longer" means longer by this factor, squared (1: strictly longer; 4, i.e.
// twice as long, still let the duplicated-triangle test mesh run away).
constexpr double kLongestEdgeRatio2 = 1;
// flip: the least share of their quad's area that each new triangle must hold.
constexpr double kMinFlipShare = 0.05;
// process: a face whose height over its longest edge is less than this share of that edge,
// squared, is a sliver, cut at its longest edge. Only faces this many splits below their input
// triangle are looked at: a sliver sequence goes on for ever, so it gets there, and most faces
// refinement visits are above it (looking at every face cost 3.4% more instructions on the
// far floor; from depth 16 on, 1.3% of the refinement's).
constexpr double kSliverHeight2 = 1e-3 * 1e-3;
constexpr int kSliverDepth = 16;
// choose_cut: the cut stays within [kMinCut, 1 - kMinCut] of the edge; bisection steps.
constexpr double kMinCut = 0.2;
constexpr int kCutSteps = 5;

// remove_vertex: the largest ring it retriangulates, and the least share of the ring's area that
// each new triangle must hold (as kMinFlipShare, against slivers on collinear ring vertices).
constexpr int kMaxRing = 10;
constexpr double kMinRemovalShare = 0.02;
// collapse_edge: the largest ring of the two vertices together (two rings of kMaxRing, less the
// two vertices and the two ring vertices they share).
constexpr int kMaxMerged = 2 * kMaxRing - 4;
// collapse_edge: only edges that deviate less than this share of the tolerance (s2), about
// 0.45 of it. In the far hyperbolic floor 88% of the collapses that passed were on such edges, and
// a quarter of the tries.
constexpr double kMaxCollapseSpoke = 0.2;
// run, remove_vertices: how many visits ahead to fetch a face, and its neighbours and vertices.
constexpr std::size_t kPrefetchFace = 8, kPrefetchAround = 4;
// write_indices: how many faces ahead it fetches.
constexpr std::uint32_t kPrefetchOutput = 16;
// remove_vertices: flip sweeps between removal rounds; remove_vertex: see there.
constexpr int kFlipSweeps = 1;
constexpr double kMinSpokeShare = 0.1;
// NewWedge::parent_v of a vertex inside one input triangle: parent_u is then the triangle's
// origin, and its attributes blend the triangle's three corners (see run()).
constexpr std::uint32_t kInsideTriangle = UINT32_MAX;
// NewWedge::vertex of a wedge whose vertex remove_vertex took out.
constexpr std::uint32_t kRemovedVertex = UINT32_MAX;

enum EdgeState : std::uint8_t { kUnknown = 0, kPass = 1, kFail = 2, kStuck = 3 };

struct Face {
  std::uint32_t w[3];   // corner wedges
  std::uint32_t v[3];   // welded vertices
  std::uint32_t nb[3];  // across edge i = (v[i], v[i+1]): a face, kBoundary, kShared or kZero
  std::uint32_t origin;
  float edge_s2[3];  // cached edge deviations (s2), valid when edge_state[i] != kUnknown
  float dev_s2;      // the face's deviation when last measured
  std::uint8_t edge_state[3];
  std::uint8_t queued, touched, dead;  // dead: removed by remove_vertex, its slot unused
  std::uint8_t depth;                  // splits since the input triangle, up to 255 (see process)
};
static_assert(sizeof(Face) == 64, "a face is one cache line");

// A face with a welded vertex repeated (zero area by position; its edges are all shared).
inline bool is_degenerate(const Face& f) {
  return f.v[0] == f.v[1] || f.v[1] == f.v[2] || f.v[0] == f.v[2];
}

// The depth of the two halves of a split face (it stops at 255).
inline std::uint8_t deeper(std::uint8_t depth) {
  return std::uint8_t(std::min(255, depth + 1));
}

class Refiner {
 public:
  // compact: remove_vertices after the refinement (Refine::compact).
  Refiner(std::span<const Patch> patches, const RefineParams& params, bool compact);
  RefineResult run();  // adaptive.cpp

 private:
  // output.cpp: the refined faces as patches of new vertices and indices.
  RefineResult output();
  // Face ids grouped by input triangle (counting sort on the origin): origin o's faces are
  // order[start[o]] to order[start[o + 1] - 1].
  struct FacesByOrigin {
    convert_detail::HugeVector<std::uint32_t> start, order;
  };
  // The faces followers copy from their leaders (origin and corner wedges of each), numbered
  // after faces_.
  struct FollowerFaces {
    convert_detail::HugeVector<std::uint32_t> origin;
    convert_detail::HugeVector<std::array<std::uint32_t, 3>> w;
  };
  struct Follower;
  // max_s2: the largest deviation of a live face (read in the same pass).
  FacesByOrigin live_faces_by_origin(double& max_s2) const;
  void copy_to_follower(const Follower& fl, const FacesByOrigin& leaders, FollowerFaces& copies);
  FacesByOrigin group_with_followers(FacesByOrigin leaders, const FollowerFaces& copies) const;
  convert_detail::HugeVector<std::uint32_t> write_new_vertices(RefineResult& result) const;
  void write_indices(const FacesByOrigin& grouped, const FollowerFaces& copies,
                     RefineResult& result) const;

  struct NewWedge {
    std::uint32_t parent_u, parent_v;  // wedges at the lower and higher welded endpoint, or
                                       // (origin, kInsideTriangle)
    std::uint32_t vertex;              // or kRemovedVertex
    float t;                           // the new vertex is parent_u + t (parent_v - parent_u)
  };
  struct WedgePair {
    std::uint32_t w_u, w_v, id;
  };

  // The patch of an original wedge (w < original_wedges_; a new wedge's patch is its parents',
  // see patch_of_new).
  std::uint32_t patch_of(std::uint32_t wedge) const {
    return std::uint32_t(std::upper_bound(wedge_base_.begin(), wedge_base_.end(), wedge) -
                         wedge_base_.begin() - 1);
  }
  std::uint32_t patch_of_origin(std::uint32_t origin) const {
    return std::uint32_t(std::upper_bound(face_base_.begin(), face_base_.end(), origin) -
                         face_base_.begin() - 1);
  }
  // The patch of new wedge nw, given the patches of the new wedges made before it (a new
  // wedge's parents may be new wedges themselves, always earlier ones).
  std::uint32_t patch_of_new(const NewWedge& nw, std::span<const std::uint32_t> earlier) const {
    if (nw.parent_v == kInsideTriangle) return patch_of_origin(nw.parent_u);
    if (nw.parent_u < original_wedges_) return patch_of(nw.parent_u);
    // The invariant whose breach once attributed wedges to the wrong patch (reads of freed
    // accessors, nondeterministic output): a new parent is always an earlier new wedge.
    CURVIFY_CHECK(nw.parent_u - original_wedges_ < earlier.size());
    return earlier[nw.parent_u - original_wedges_];
  }
  // The corner wedges (global) of input triangle `origin`.
  std::array<std::uint32_t, 3> corners_of_origin(std::uint32_t origin) const {
    const std::uint32_t p = patch_of_origin(origin);
    const std::size_t t = std::size_t(origin - face_base_[p]) * 3;
    const auto& idx = patches_[p].indices;
    return {wedge_base_[p] + idx[t], wedge_base_[p] + idx[t + 1], wedge_base_[p] + idx[t + 2]};
  }
  bool is_inside_wedge(std::uint32_t w) const {
    return w >= original_wedges_ && new_wedges_[w - original_wedges_].parent_v == kInsideTriangle;
  }
  bool edge_fails(std::uint32_t u, std::uint32_t v, double& s2) const {
    if (u > v) std::swap(u, v);
    return ctx_.segment_fails(pos_[u], pos_[v], p4_[u], p4_[v], s2);
  }
  double length2(std::uint32_t u, std::uint32_t v) const {
    const Vec3 d = pos_[u] - pos_[v];
    return dot(d, d);
  }
  // Edge order for "the longest edge": by length, ties by welded key, so that every face that
  // holds the same edges (a triangle and its reversed copy) picks the same one.
  bool longer(std::uint32_t u, std::uint32_t v, double len2, std::uint64_t key) const {
    const double l = length2(u, v);
    return l > len2 || (l == len2 && edge_key(u, v) < key);
  }
  // The slot of face g whose edge joins u and v (either orientation), or -1.
  int slot_of(const Face& g, std::uint32_t u, std::uint32_t v) const {
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = g.v[j], b = g.v[(j + 1) % 3];
      if ((a == u && b == v) || (a == v && b == u)) return j;
    }
    return -1;
  }
  std::uint32_t wedge_between(std::uint32_t w_at_u, std::uint32_t w_at_v, std::uint32_t m);
  float split_fraction(const Face& x, int i, std::uint32_t u, std::uint32_t v) const;
  // A cut of edge (u, v), u < v, at fraction t from u: the new point and the deviations of the
  // pieces (u, m) [0] and (v, m) [1] as edge_fails gives them.
  struct Cut {
    float t = 0.5f;
    Vec3 pm;
    Point4 p4;
    double s2[2] = {0, 0};
    bool fails[2] = {false, false};
  };
  bool cut_at(std::uint32_t u, std::uint32_t v, float t, Cut& c) const;
  bool choose_cut(const Face& x, int i, std::uint32_t u, std::uint32_t v, Cut& cut) const;
  void link_shared(std::uint32_t f);
  void unlink_shared(std::uint32_t f);
  bool split(std::uint32_t f, int i);
  // settled: after refinement, the new faces must meet the tolerance (centroids too) and are
  // not queued.
  bool flip(std::uint32_t f, int i, bool settled = false);
  bool split_across_first(std::uint32_t f, int i);
  void relink(std::uint32_t across, std::uint32_t a, std::uint32_t b, std::uint32_t from,
              std::uint32_t to);
  void bisect_shared(std::uint32_t u, std::uint32_t v, std::uint32_t m);
  void queue(std::uint32_t f) {
    Face& x = faces_[f];
    x.touched = 1;
    if (!x.queued) x.queued = 1, next_.push_back(f);
  }
  void process(std::uint32_t f);
  // The edge process cuts: its slot in the face (-1: none fails) and rank (0 an inner edge of
  // the input triangle, 1 one of its own edges, 2 too long).
  struct FailingEdge {
    int slot = -1, rank = -1;
  };
  FailingEdge worst_failing_edge(std::uint32_t f, const bool stuck[3], double s2[3]);
  bool cut_failing_edge(std::uint32_t f, const FailingEdge& worst);
  void settle(std::uint32_t f, double edges_s2);
  // Rounds visit faces that lie anywhere in the face array, and each visit reads the face's
  // neighbours and vertices: the loops fetch a face kPrefetchFace visits ahead (prefetch_face)
  // and its neighbours and vertices kPrefetchAround ahead (prefetch_around). Forced inline: as
  // calls, the refinement loop ran about 20% slower (best of three, 533 ms against 435 ms).
  [[gnu::always_inline]] void prefetch_face(std::uint32_t f) const {
    __builtin_prefetch(&faces_[f]);
  }
  [[gnu::always_inline]] void prefetch_around(std::uint32_t f) const {
    const Face& x = faces_[f];
    for (int k = 0; k < 3; ++k) {
      if (x.nb[k] < kZero) __builtin_prefetch(&faces_[x.nb[k]]);
      __builtin_prefetch(&pos_[x.v[k]]);
      __builtin_prefetch(&p4_[x.v[k]]);
    }
  }
  // remove_vertices: prefetch_around the first face f of vertex v's ring, and the record of v's
  // wedge there, which walk_ring reads next (is_inside_wedge: 27% of walk_ring's time missed
  // the cache there).
  [[gnu::always_inline]] void prefetch_ring(std::uint32_t v, std::uint32_t f) const {
    prefetch_around(f);
    const Face& x = faces_[f];
    const int k = x.v[0] == v ? 0 : x.v[1] == v ? 1 : 2;
    if (x.w[k] >= original_wedges_) __builtin_prefetch(&new_wedges_[x.w[k] - original_wedges_]);
  }
  // The faces around a vertex inside one input triangle, in order: star[i] = (vertex, ring[i],
  // ring[i + 1]); outer[i] is what lies across that face's ring edge.
  struct Outer {
    std::uint32_t nb;
    std::uint8_t state;
    float s2;
  };
  struct Ring {
    int n = 0;
    std::uint32_t origin = 0, wedge = 0;  // of the vertex
    std::uint32_t star[kMaxRing], ring[kMaxRing], ring_w[kMaxRing];
    float spoke[kMaxRing];  // s2 of edge (vertex, ring[i])
    Outer outer[kMaxRing];
  };
  bool walk_ring(std::uint32_t vertex, std::uint32_t first_face, Ring& r) const;
  void remove_vertices();
  // Both take the vertex's ring as walk_ring gave it.
  bool remove_vertex(std::uint32_t vertex, const Ring& r,
                     convert_detail::HugeVector<std::uint32_t>& face_at);
  struct RingTriangulation;  // compact.cpp
  void replace_star(std::uint32_t vertex, const Ring& r, const RingTriangulation& t,
                    convert_detail::HugeVector<std::uint32_t>& face_at);
  bool collapse_edge(std::uint32_t vertex, const Ring& rv,
                     convert_detail::HugeVector<std::uint32_t>& face_at);
  // A fan from a point p over a ring polygon (a vertex `self` placed at p, its spokes to the
  // ring, one triangle per ring edge), measured.
  struct Fan {
    Vec3 p;
    Point4 p4;
    float spoke[kMaxMerged];  // s2 of (self, ring[k])
    float face[kMaxMerged];   // s2 of the centroid of (self, ring[k], ring[k + 1])
  };
  // The ring as measure_fan reads it: its vertices, their positions and ported points (copied
  // once, as every candidate reads them all).
  struct FanRing {
    int n = 0;
    std::uint32_t id[kMaxMerged];
    Vec3 pos[kMaxMerged];
    Point4 p4[kMaxMerged];
    Vec3 normal;   // of the ring polygon, unit
    double area2;  // twice its area
  };
  double measure_fan(std::uint32_t self, const FanRing& ring, const Vec3& p, const Point4* p4,
                     Fan& fan) const;
  std::uint32_t removal_ring_[kMaxMerged];  // the ring of the last vertex removed
  int removal_ring_size_ = 0;
  // The first phase cuts only edges of input triangles (and flips inner ones); a face whose
  // only failures are inner edges or its centroid waits for the second phase.
  void defer(std::uint32_t f) { deferred_.push_back(f); }
  bool first_phase_ = false;
  convert_detail::HugeVector<std::uint32_t> deferred_;
  void check_budget() const {
    if (faces_.size() > params_.max_triangles)
      convert_detail::throw_over_triangle_budget("refinement", params_.max_triangles, "triangles");
  }

  const RefineParams params_;
  const bool compact_;
  DeviationContext ctx_;
  std::span<const Patch> patches_;
  std::vector<std::uint32_t> wedge_base_;  // first global wedge of each patch
  std::vector<std::uint32_t> face_base_;   // first origin of each patch
  std::uint32_t original_wedges_ = 0;
  std::uint32_t original_vertices_ = 0;
  // Per input triangle: not degenerate, so a point inside it has barycentric coordinates.
  std::vector<std::uint8_t> has_area_;

  convert_detail::ChunkedArray<Vec3> pos_;  // welded vertices
  convert_detail::ChunkedArray<Point4> p4_;
  convert_detail::ChunkedArray<std::uint32_t> wedge_vertex_;
  convert_detail::ChunkedArray<NewWedge> new_wedges_;
  convert_detail::ChunkedArray<Face> faces_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> shared_;  // edge -> faces
  std::vector<WedgePair> wedges_seen_;                                    // scratch of one split
  float split_t_ = 0.5f;  // the fraction of the current split, from its lower end
  // A triangle whose three welded vertices another face already has (a duplicate, or the
  // reversed copy of double-sided geometry) follows that face: it is not refined itself but
  // receives the same sub-triangles, with its own corner attributes and orientation.
  struct Follower {
    std::uint32_t origin, leader_origin;
    std::uint32_t w[3];
  };
  std::vector<Follower> followers_;
  std::size_t nonmanifold_edges_ = 0, degenerate_faces_ = 0, duplicate_faces_ = 0;
  std::size_t removed_vertices_ = 0, merged_vertices_ = 0;
  convert_detail::HugeVector<std::uint32_t> next_;
  std::size_t precision_limited_ = 0;
};

}  // namespace curvify::refine_detail
