// Adaptive refinement of triangle patches (math.md, "Adaptive refinement").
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
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include "convert_internal.h"

namespace curvify {

namespace {

using convert_detail::DeviationContext;
using convert_detail::edge_key;

constexpr std::uint32_t kBoundary = UINT32_MAX;      // no face across the edge
constexpr std::uint32_t kShared = UINT32_MAX - 1;    // see Refiner::shared_
constexpr std::uint32_t kZero = UINT32_MAX - 2;      // a zero-length edge (repeated vertex)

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
  float edge_s2[3];     // cached edge deviations (s2), valid when edge_state[i] != kUnknown
  float dev_s2;         // the face's deviation when last measured
  std::uint8_t edge_state[3];
  std::uint8_t queued, touched, dead;  // dead: removed by remove_vertex, its slot unused
  std::uint8_t depth;  // splits since the input triangle, up to 255 (see process)
};
static_assert(sizeof(Face) == 64, "a face is one cache line");

// The depth of the two halves of a split face (it stops at 255).
std::uint8_t deeper(std::uint8_t depth) { return std::uint8_t(std::min(255, depth + 1)); }

class Refiner {
 public:
  // compact: remove_vertices after the refinement (Refine::compact).
  Refiner(std::span<const Patch> patches, const RefineParams& params, bool compact);
  RefineResult run();

 private:
  struct NewWedge {
    std::uint32_t parent_u, parent_v;  // wedges at the lower and higher welded endpoint, or
                                       // (origin, kInsideTriangle)
    std::uint32_t vertex;              // or kRemovedVertex
    float t;  // the new vertex is parent_u + t (parent_v - parent_u)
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
    return nw.parent_u < original_wedges_ ? patch_of(nw.parent_u)
                                          : earlier[nw.parent_u - original_wedges_];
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
  // Rounds visit faces that lie anywhere in the face array, and each visit reads the face's
  // neighbours and vertices: the loops fetch a face kPrefetchFace visits ahead (prefetch_face)
  // and its neighbours and vertices kPrefetchAround ahead (prefetch_around). Forced inline: as
  // calls, the refinement loop ran about 20% slower (best of three, 533 ms against 435 ms).
  [[gnu::always_inline]] void prefetch_face(std::uint32_t f) const { __builtin_prefetch(&faces_[f]); }
  [[gnu::always_inline]] void prefetch_around(std::uint32_t f) const {
    const Face& x = faces_[f];
    for (int k = 0; k < 3; ++k) {
      if (x.nb[k] < kZero) __builtin_prefetch(&faces_[x.nb[k]]);
      __builtin_prefetch(&pos_[x.v[k]]);
      __builtin_prefetch(&p4_[x.v[k]]);
    }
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
  double measure_fan(std::uint32_t self, const FanRing& ring, const Vec3& p, Fan& fan) const;
  std::uint32_t removal_ring_[kMaxMerged];  // the ring of the last vertex removed
  int removal_ring_size_ = 0;
  // The first phase cuts only edges of input triangles (and flips inner ones); a face whose
  // only failures are inner edges or its centroid waits for the second phase.
  void defer(std::uint32_t f) { deferred_.push_back(f); }
  bool first_phase_ = false;
  convert_detail::HugeVector<std::uint32_t> deferred_;
  void check_budget() const {
    if (faces_.size() > params_.max_triangles)
      throw Error("refinement needs more than " + std::to_string(params_.max_triangles) +
                  " triangles (the --max-triangles limit); raise the tolerance or the limit");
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
  std::vector<WedgePair> wedges_seen_;  // scratch of one split
  float split_t_ = 0.5f;                // the fraction of the current split, from its lower end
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

Refiner::Refiner(std::span<const Patch> patches, const RefineParams& params, bool compact)
    : params_(params), compact_(compact), patches_(patches) {
  ctx_.g = params.geometry;
  ctx_.inv_radius = 1.0 / params.radius;
  ctx_.tolerance = params.tolerance / params.radius;
  ctx_.max_edge = params.max_edge / params.radius;
  ctx_.init();

  std::vector<Vec3> all;
  std::size_t n_faces = 0;
  for (const Patch& p : patches) {
    wedge_base_.push_back(std::uint32_t(all.size()));
    all.insert(all.end(), p.positions.begin(), p.positions.end());
    n_faces += p.indices.size() / 3;
  }
  original_wedges_ = std::uint32_t(all.size());
  {
    std::vector<Vec3> welded;
    const std::vector<std::uint32_t> ids = convert_detail::weld_positions(all, welded);
    for (const std::uint32_t id : ids) wedge_vertex_.push_back(id);
    for (const Vec3& p : welded) pos_.push_back(p), p4_.push_back(ctx_.port(p));
    original_vertices_ = std::uint32_t(welded.size());
  }
  all = {};
  (void)n_faces;
  std::uint32_t origin = 0;
  std::map<std::array<std::uint32_t, 3>, std::uint32_t> triples;  // sorted vertices -> origin
  for (std::size_t pi = 0; pi < patches.size(); ++pi) {
    face_base_.push_back(origin);
    const auto& idx = patches[pi].indices;
    const std::uint32_t base = wedge_base_[pi];
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3, ++origin) {
      Face f{};
      for (int k = 0; k < 3; ++k) {
        f.w[k] = base + idx[t + k];
        f.v[k] = wedge_vertex_[f.w[k]];
      }
      f.origin = origin;
      {
        const Vec3 a = pos_[f.v[0]], e0 = pos_[f.v[1]] - a, e1 = pos_[f.v[2]] - a;
        const Vec3 n = cross(e0, e1);
        const double l2 = std::max(dot(e0, e0), dot(e1, e1));
        has_area_.push_back(dot(n, n) > 1e-12 * l2 * l2);
      }
      if (f.v[0] != f.v[1] && f.v[1] != f.v[2] && f.v[0] != f.v[2]) {
        std::array<std::uint32_t, 3> key = {f.v[0], f.v[1], f.v[2]};
        std::sort(key.begin(), key.end());
        const auto [it, fresh] = triples.emplace(key, origin);
        duplicate_faces_ += !fresh;
        if (!fresh && params.follow_duplicates) {
          followers_.push_back({origin, it->second, {f.w[0], f.w[1], f.w[2]}});
          continue;
        }
      }
      faces_.push_back(f);
    }
  }
  face_base_.push_back(origin);

  // Neighbours: pair the two faces of each welded edge; anything else is a shared edge.
  struct Use {
    std::uint64_t key;
    std::uint32_t face;
    std::uint32_t slot;
  };
  convert_detail::HugeVector<Use> uses;
  uses.reserve(faces_.size() * 3);
  std::vector<char> special(faces_.size(), 0);  // degenerate faces: all edges shared
  for (std::uint32_t f = 0; f < faces_.size(); ++f) {
    const Face& x = faces_[f];
    if (x.v[0] == x.v[1] || x.v[1] == x.v[2] || x.v[0] == x.v[2]) special[f] = 1, ++degenerate_faces_;
    for (std::uint32_t i = 0; i < 3; ++i)
      if (x.v[i] != x.v[(i + 1) % 3]) uses.push_back({edge_key(x.v[i], x.v[(i + 1) % 3]), f, i});
  }
  std::sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) {
    return a.key != b.key ? a.key < b.key : a.face != b.face ? a.face < b.face : a.slot < b.slot;
  });
  for (std::size_t f = 0; f < faces_.size(); ++f)
    for (Face& x = faces_[f]; int i : {0, 1, 2}) x.nb[i] = x.v[i] == x.v[(i + 1) % 3] ? kZero : kBoundary;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    bool plain = j - i == 2 && uses[i].face != uses[i + 1].face && !special[uses[i].face] &&
                 !special[uses[i + 1].face];
    if (plain) {
      // Two faces with the same three vertices (a reversed or repeated triangle) would give
      // two distinct edges between the same vertices after a split: keep them shared.
      const Face &a = faces_[uses[i].face], &b = faces_[uses[i + 1].face];
      const std::uint32_t oa = a.v[(uses[i].slot + 2) % 3], ob = b.v[(uses[i + 1].slot + 2) % 3];
      plain = oa != ob;
    }
    if (plain) {
      faces_[uses[i].face].nb[uses[i].slot] = uses[i + 1].face;
      faces_[uses[i + 1].face].nb[uses[i + 1].slot] = uses[i].face;
    } else if (j - i > 1 || special[uses[i].face]) {
      if (j - i > 2) ++nonmanifold_edges_;
      auto& list = shared_[uses[i].key];
      for (std::size_t k = i; k < j; ++k) {
        faces_[uses[k].face].nb[uses[k].slot] = kShared;
        list.push_back(uses[k].face);
      }
    }
    i = j;
  }
}

std::uint32_t Refiner::wedge_between(std::uint32_t w_u, std::uint32_t w_v, std::uint32_t m) {
  for (const WedgePair& s : wedges_seen_)
    if (s.w_u == w_u && s.w_v == w_v) return s.id;
  const std::uint32_t id = original_wedges_ + std::uint32_t(new_wedges_.size());
  new_wedges_.push_back({w_u, w_v, m, split_t_});
  wedge_vertex_.push_back(m);
  wedges_seen_.push_back({w_u, w_v, id});
  return id;
}

void Refiner::link_shared(std::uint32_t f) {
  const Face& x = faces_[f];
  for (int i = 0; i < 3; ++i)
    if (x.nb[i] == kShared) shared_[edge_key(x.v[i], x.v[(i + 1) % 3])].push_back(f);
}

void Refiner::unlink_shared(std::uint32_t f) {
  const Face& x = faces_[f];
  for (int i = 0; i < 3; ++i) {
    if (x.nb[i] != kShared) continue;
    const auto it = shared_.find(edge_key(x.v[i], x.v[(i + 1) % 3]));
    if (it == shared_.end()) continue;
    auto& list = it->second;
    const auto pos = std::find(list.begin(), list.end(), f);
    if (pos != list.end()) list.erase(pos);
    if (list.empty()) shared_.erase(it);
  }
}

// Where to cut edge i (u < v) of face x, as a fraction from u. The midpoint deviation of a
// piece of an edge falls with the square of its length, so an edge that deviates s needs
// k = ceil(sqrt(s / tolerance)) equal pieces; cutting at floor(k / 2) / k leaves pieces that
// need floor(k / 2) and ceil(k / 2), and the edge ends in k pieces instead of the next power
// of two (k = 3 by bisection takes 4 pieces, 16/9 the triangles of a 3 x 3 split). The same
// for the length over max_edge. An estimate only: every piece is measured again.
float Refiner::split_fraction(const Face& x, int i, std::uint32_t u, std::uint32_t v) const {
  int k = 2;
  if (x.edge_state[i] == kFail) {
    const double ratio = double(x.edge_s2[i]) / ctx_.tolerance_s2;  // ~ (s / tolerance)^2
    if (ratio > 1) k = std::max(k, int(std::ceil(std::sqrt(std::sqrt(ratio)) * (1 - 1e-6))));
    if (ctx_.too_long(p4_[u], p4_[v]))
      k = std::max(k, int(std::ceil(distance(ctx_.g, p4_[u], p4_[v]) / ctx_.max_edge *
                                    (1 - 1e-6))));
  }
  if (k % 2 == 0 || k > 64) return 0.5f;
  return float(double(k / 2) / k);
}

// The cut of (u, v) at t, measured; false when float32 has no point there between the ends.
bool Refiner::cut_at(std::uint32_t u, std::uint32_t v, float t, Cut& c) const {
  c.t = t;
  c.pm = blend_position(pos_[u], pos_[v], pos_[u], t, 0.0);
  if (c.pm == pos_[u] || c.pm == pos_[v]) return false;
  c.p4 = ctx_.port(c.pm);
  // The pieces in edge_fails' order: the new vertex has the highest index.
  c.fails[0] = ctx_.segment_fails(pos_[u], c.pm, p4_[u], c.p4, c.s2[0]);
  c.fails[1] = ctx_.segment_fails(pos_[v], c.pm, p4_[v], c.p4, c.s2[1]);
  return true;
}

// Where to cut edge i (u < v) of face x, measured rather than assumed: in curved space an
// edge does not bend evenly (far from the origin one half deviates more). An edge that one cut
// can bring within the tolerance (split_fraction says k = 2) is cut where both pieces pass: the
// midpoint when it does, else the point found by bisection on which piece deviates more. An
// edge that needs three pieces is cut at 1/3 or 2/3, whichever leaves the short piece passing
// and the long one bent less.
bool Refiner::choose_cut(const Face& x, int i, std::uint32_t u, std::uint32_t v, Cut& cut) const {
  const float t0 = split_fraction(x, i, u, v);
  if (!cut_at(u, v, t0, cut)) return t0 != 0.5f && cut_at(u, v, 0.5f, cut);
  if (t0 == float(1.0 / 3.0) && x.edge_state[i] == kFail) {
    // Three pieces: the short one at the end where it passes with the longer piece less bent.
    Cut c;
    if (cut_at(u, v, float(2.0 / 3.0), c) &&
        (cut.fails[0] ? !c.fails[1] || c.s2[1] < cut.s2[0] : !c.fails[1] && c.s2[0] < cut.s2[1]))
      cut = c;
    return true;
  }
  if (t0 != 0.5f || !(cut.fails[0] || cut.fails[1]) || x.edge_state[i] != kFail) return true;
  if (ctx_.too_long(p4_[u], p4_[v])) return true;
  // Both pieces failing: no cut helps; one failing: move the cut toward its end.
  if (cut.fails[0] && cut.fails[1]) return true;
  double lo = 0.5, hi = 0.5;
  if (cut.s2[0] > cut.s2[1])
    lo = kMinCut;
  else
    hi = 1 - kMinCut;
  for (int step = 0; step < kCutSteps; ++step) {
    const float t = float(0.5 * (lo + hi));
    Cut c;
    if (!cut_at(u, v, t, c)) break;
    if (!c.fails[0] && !c.fails[1]) {
      cut = c;
      break;
    }
    if (c.fails[0] && c.fails[1]) break;
    (c.s2[0] > c.s2[1] ? hi : lo) = t;
  }
  return true;
}

// Bisects face f at its edge i and the neighbour across it (if plain), or every face of a
// shared edge. Returns false when float32 has no point between the ends.
bool Refiner::split(std::uint32_t f, int i) {
  std::uint32_t u = faces_[f].v[i], v = faces_[f].v[(i + 1) % 3];
  if (u > v) std::swap(u, v);
  Cut cut;
  if (!choose_cut(faces_[f], i, u, v, cut)) return false;
  split_t_ = cut.t;
  const std::uint32_t m = std::uint32_t(pos_.size());
  pos_.push_back(cut.pm);
  p4_.push_back(cut.p4);
  wedges_seen_.clear();

  if (faces_[f].nb[i] == kShared) {
    bisect_shared(u, v, m);
    check_budget();
    return true;
  }

  // Plain bisection of f and (if any) its neighbour g. For a face (c0, c1, c2) split at edge
  // c0 c1: A = (c0, m, c2) stays in place, B = (m, c1, c2) is new.
  const std::uint32_t g = faces_[f].nb[i];
  const int j = g < kZero ? slot_of(faces_[g], u, v) : -1;
  // A cut inside one input triangle: its wedge blends the triangle's corners directly, so that
  // no other wedge depends on it and remove_vertex may take it out again.
  const std::uint32_t origin = faces_[f].origin;
  const bool inside = g < kZero && faces_[g].origin == origin && has_area_[origin];
  const std::size_t first_new_wedge = new_wedges_.size();
  std::uint32_t halves[2][2];  // [side][0: the half holding the edge's first vertex, 1: second]
  const std::uint32_t sides[2] = {f, g < kZero ? g : kBoundary};
  const int slots[2] = {i, j};
  for (int s = 0; s < 2; ++s) {
    const std::uint32_t x = sides[s];
    if (x == kBoundary) break;
    const int k = slots[s];
    const Face old = faces_[x];
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    // Wedge at u first: the canonical parent order.
    const bool u_first = old.v[k] == u;
    const std::uint32_t mw = u_first ? wedge_between(old.w[k], old.w[k1], m)
                                     : wedge_between(old.w[k1], old.w[k], m);
    const std::uint32_t b = std::uint32_t(faces_.size());
    Face A = old, B = old;
    A.depth = B.depth = deeper(old.depth);
    A.w[k1] = mw, A.v[k1] = m;
    B.w[k] = mw, B.v[k] = m;
    // A: edges (c0, m) [slot k, across: the other side's half], (m, c2) [slot k1 -> B],
    // (c2, c0) [slot k2, unchanged]. B: (m, c1) [slot k], (c1, c2) [slot k1, old], (c2, m)
    // [slot k2 -> A].
    A.nb[k1] = b, A.edge_state[k] = A.edge_state[k1] = kUnknown;
    B.nb[k2] = x, B.edge_state[k] = B.edge_state[k2] = kUnknown;
    A.nb[k] = B.nb[k] = kBoundary;  // linked below
    B.queued = 0;  // B is new (A keeps x's place in the queue)
    faces_[x] = A;
    faces_.push_back(B);
    // The old neighbour across (c1, c2) now borders B.
    const std::uint32_t n12 = old.nb[k1];
    if (n12 < kZero) {
      Face& n = faces_[n12];
      const int t = slot_of(n, old.v[k1], old.v[k2]);
      n.nb[t] = b;
    } else if (n12 == kShared) {
      auto& list = shared_[edge_key(old.v[k1], old.v[k2])];
      std::replace(list.begin(), list.end(), x, b);
    }
    // halves[s][0] holds u, halves[s][1] holds v (A holds old.v[k], B old.v[k1]).
    halves[s][0] = old.v[k] == u ? x : b;
    halves[s][1] = old.v[k] == u ? b : x;
    queue(x);
    queue(b);
  }
  if (inside)
    for (std::size_t k = first_new_wedge; k < new_wedges_.size(); ++k)
      new_wedges_[k].parent_u = origin, new_wedges_[k].parent_v = kInsideTriangle;
  // Link the halves across the split edge: the u halves together, the v halves together.
  for (int h = 0; h < 2; ++h) {
    const std::uint32_t a = halves[0][h];
    const std::uint32_t c = sides[1] == kBoundary ? kBoundary : halves[1][h];
    const std::uint32_t end = h == 0 ? u : v;
    const std::uint8_t state = cut.fails[h] ? kFail : kPass;
    const float s2 = float(cut.s2[h]);
    Face& fa = faces_[a];
    const int sa = slot_of(fa, end, m);
    fa.nb[sa] = c;
    fa.edge_state[sa] = state, fa.edge_s2[sa] = s2;
    if (c != kBoundary) {
      Face& fc = faces_[c];
      const int sc = slot_of(fc, end, m);
      fc.nb[sc] = a;
      fc.edge_state[sc] = state, fc.edge_s2[sc] = s2;
    }
  }
  check_budget();
  return true;
}

// Before edge i of face f is split, a face across it whose longest edge is longer and fails
// too is split there first (longest-edge propagation, as in Rivara's bisection).
// Otherwise a face can be cut again and again at a short edge by its neighbours' choices: each
// cut halves its height over its long edge, and such a sliver sequence never meets the
// tolerance (the runaway on duplicated and reversed triangles, whose every edge is shared).
bool Refiner::split_across_first(std::uint32_t f, int i) {
  const std::uint32_t u = faces_[f].v[i], v = faces_[f].v[(i + 1) % 3];
  const double len2 = length2(u, v);
  auto try_face = [&](std::uint32_t g) {
    Face& y = faces_[g];
    if (y.v[0] == y.v[1] || y.v[1] == y.v[2] || y.v[0] == y.v[2]) return false;
    int longest = -1;
    double best = kLongestEdgeRatio2 * len2;
    for (int k = 0; k < 3; ++k) {
      const double l = length2(y.v[k], y.v[(k + 1) % 3]);
      if (l > best) best = l, longest = k;
    }
    if (longest < 0 || y.edge_state[longest] == kStuck) return false;
    if (y.edge_state[longest] == kUnknown) {
      double s2 = 0;
      const bool fails = edge_fails(y.v[longest], y.v[(longest + 1) % 3], s2);
      y.edge_state[longest] = fails ? kFail : kPass;
      y.edge_s2[longest] = float(s2);
    }
    return y.edge_state[longest] == kFail && split(g, longest);
  };
  const std::uint32_t g = faces_[f].nb[i];
  if (g < kZero) return try_face(g);
  if (g != kShared) return false;
  const auto it = shared_.find(edge_key(u, v));
  if (it == shared_.end()) return false;
  const std::vector<std::uint32_t> list = it->second;
  for (const std::uint32_t e : list)
    if (e != f && try_face(e)) return true;
  return false;
}

// The face across edge (a, b) of a face that was `from` now sees `to` there.
void Refiner::relink(std::uint32_t across, std::uint32_t a, std::uint32_t b, std::uint32_t from,
                     std::uint32_t to) {
  if (across < kZero) {
    Face& n = faces_[across];
    n.nb[slot_of(n, a, b)] = to;
  } else if (across == kShared) {
    auto& list = shared_[edge_key(a, b)];
    std::replace(list.begin(), list.end(), from, to);
  }
}

// Replaces the failing edge i = (a, b) of face f = (a, b, c) and its neighbour g = (b, a, d) by
// the other diagonal (c, d) of their quad, when that deviates strictly less. Bisections leave
// long edges from each new vertex to the opposite corner; three bisections of a triangle and
// one flip are the 1-to-4 split, whose inner edges join edge midpoints. Only inside one input
// triangle (the two faces are coplanar, so the Euclidean surface and its attributes stay
// exactly as they were) and only for a strictly convex quad. Flips strictly decrease the sum of
// the edges' (fixed) deviations, so they cannot cycle.
bool Refiner::flip(std::uint32_t f, int i, bool settled) {
  const std::uint32_t g = faces_[f].nb[i];
  if (g >= kZero || faces_[g].origin != faces_[f].origin) return false;
  const Face x = faces_[f], y = faces_[g];
  const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
  const std::uint32_t a = x.v[i], b = x.v[i1], c = x.v[i2];
  const int j = slot_of(y, a, b);
  const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
  if (y.v[j] != b || y.w[j] != x.w[i1] || y.w[j1] != x.w[i]) return false;
  const std::uint32_t d = y.v[j2];
  if (d == c) return false;
  // Both new triangles hold at least kMinFlipShare of the quad's area: a corner close to the
  // new diagonal would make a sliver whose later split points fall on that corner in float32.
  const Vec3 n = cross(pos_[b] - pos_[a], pos_[c] - pos_[a]);
  const double area_f = dot(n, n), area_g = dot(cross(pos_[a] - pos_[b], pos_[d] - pos_[b]), n);
  const double min_area = kMinFlipShare * (area_f + area_g);
  if (!(dot(cross(pos_[d] - pos_[a], pos_[c] - pos_[a]), n) > min_area) ||
      !(dot(cross(pos_[b] - pos_[d], pos_[c] - pos_[d]), n) > min_area))
    return false;
  double s2 = 0;
  const bool fails = edge_fails(c, d, s2);
  if (!(float(s2) < x.edge_s2[i])) return false;
  // f becomes (a, d, c): edge 0 = g's (a, d), edge 1 = the new (d, c), edge 2 = f's (c, a).
  // g becomes (d, b, c): edge 0 = g's (d, b), edge 1 = f's (b, c), edge 2 = the new (c, d).
  Face F = x, G = y;
  F.depth = G.depth = std::max(x.depth, y.depth);
  F.v[0] = a, F.w[0] = x.w[i], F.v[1] = d, F.w[1] = y.w[j2], F.v[2] = c, F.w[2] = x.w[i2];
  F.nb[0] = y.nb[j1], F.edge_state[0] = y.edge_state[j1], F.edge_s2[0] = y.edge_s2[j1];
  F.nb[1] = g, F.edge_state[1] = fails ? kFail : kPass, F.edge_s2[1] = float(s2);
  F.nb[2] = x.nb[i2], F.edge_state[2] = x.edge_state[i2], F.edge_s2[2] = x.edge_s2[i2];
  G.v[0] = d, G.w[0] = y.w[j2], G.v[1] = b, G.w[1] = x.w[i1], G.v[2] = c, G.w[2] = x.w[i2];
  G.nb[0] = y.nb[j2], G.edge_state[0] = y.edge_state[j2], G.edge_s2[0] = y.edge_s2[j2];
  G.nb[1] = x.nb[i1], G.edge_state[1] = x.edge_state[i1], G.edge_s2[1] = x.edge_s2[i1];
  G.nb[2] = f, G.edge_state[2] = F.edge_state[1], G.edge_s2[2] = F.edge_s2[1];
  if (settled) {
    double dev[2];
    const Face* both[2] = {&F, &G};
    for (int k = 0; k < 2; ++k) {
      const Face& h = *both[k];
      dev[k] = std::max({double(h.edge_s2[0]), double(h.edge_s2[1]), double(h.edge_s2[2]),
                         ctx_.centroid_s2(pos_[h.v[0]], pos_[h.v[1]], pos_[h.v[2]], p4_[h.v[0]],
                                          p4_[h.v[1]], p4_[h.v[2]])});
      if (dev[k] > ctx_.tolerance_s2) return false;
    }
    F.dev_s2 = float(dev[0]), G.dev_s2 = float(dev[1]);
    F.touched = G.touched = 1;
  }
  faces_[f] = F;
  faces_[g] = G;
  relink(F.nb[0], a, d, g, f);
  relink(G.nb[1], b, c, f, g);
  if (!settled) queue(f), queue(g);
  return true;
}

void Refiner::bisect_shared(std::uint32_t u, std::uint32_t v, std::uint32_t m) {
  const auto it = shared_.find(edge_key(u, v));
  if (it == shared_.end()) return;
  std::vector<std::uint32_t> list = it->second;
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
  for (const std::uint32_t e : list) {
    unlink_shared(e);
    const Face old = faces_[e];
    auto mid = [&](std::uint32_t wa, std::uint32_t wb) {
      if (wedge_vertex_[wa] != u) std::swap(wa, wb);
      return wedge_between(wa, wb, m);
    };
    int rep = -1;
    for (int k = 0; k < 3; ++k)
      if (old.v[k] == old.v[(k + 1) % 3]) rep = k;
    Face A = old, B = old;
    A.depth = B.depth = deeper(old.depth);
    std::uint32_t wa[3], wb[3];
    if (rep >= 0) {
      // (c0, c1, c2) with c0, c1 at one position: the face is the segment c1 c2 (and c2 c0);
      // it becomes (c0, c1, m) and (m, m, c2), both still degenerate.
      const int k0 = rep, k1 = (rep + 1) % 3, k2 = (rep + 2) % 3;
      const std::uint32_t m1 = mid(old.w[k1], old.w[k2]), m2 = mid(old.w[k2], old.w[k0]);
      wa[0] = old.w[k0], wa[1] = old.w[k1], wa[2] = m1;
      wb[0] = m2, wb[1] = m1, wb[2] = old.w[k2];
    } else {
      int k = 0;
      while (edge_key(old.v[k], old.v[(k + 1) % 3]) != edge_key(u, v)) ++k;
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const std::uint32_t mw = mid(old.w[k], old.w[k1]);
      wa[0] = old.w[k], wa[1] = mw, wa[2] = old.w[k2];
      wb[0] = mw, wb[1] = old.w[k1], wb[2] = old.w[k2];
    }
    // The two halves keep only shared links: edges touching m are shared between the faces
    // of this split, the others keep their old classification (re-derived by position).
    auto make = [&](Face& x, const std::uint32_t (&w)[3]) {
      for (int k = 0; k < 3; ++k) x.w[k] = w[k], x.v[k] = wedge_vertex_[w[k]];
      for (int k = 0; k < 3; ++k) {
        x.edge_state[k] = kUnknown;
        x.nb[k] = x.v[k] == x.v[(k + 1) % 3] ? kZero : kShared;
      }
    };
    make(A, wa);
    make(B, wb);
    B.queued = 0;
    const std::uint32_t b = std::uint32_t(faces_.size());
    faces_[e] = A;
    faces_.push_back(B);
    // An old plain edge of the face (c1 c2 now in B, c2 c0 in A) keeps its neighbour.
    for (const std::uint32_t x : {e, b}) {
      Face& fx = faces_[x];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a0 = fx.v[k], a1 = fx.v[(k + 1) % 3];
        if (a0 == m || a1 == m || a0 == a1) continue;
        const int ok = slot_of(old, a0, a1);
        if (ok >= 0 && old.nb[ok] < kZero) {
          fx.nb[k] = old.nb[ok];
          fx.edge_state[k] = old.edge_state[ok], fx.edge_s2[k] = old.edge_s2[ok];
          Face& n = faces_[old.nb[ok]];
          n.nb[slot_of(n, a0, a1)] = x;
        }
      }
      link_shared(x);
      queue(x);
    }
  }
}

void Refiner::process(std::uint32_t f) {
  bool stuck[3] = {false, false, false};  // edges float32 cannot split (this visit)
  for (int attempt = 0; attempt < 4; ++attempt) {
    Face& x = faces_[f];
    // Edge i joins two faces of one input triangle (it may be flipped; its rank is below the
    // input triangle's own edges).
    auto inner_edge = [&](int i) { return x.nb[i] < kZero && faces_[x.nb[i]].origin == x.origin; };
    double s2[3] = {0, 0, 0};
    int worst = -1, worst_rank = -1;
    double worst_s2 = -1;
    std::uint64_t worst_key = 0;
    for (int i = 0; i < 3; ++i) {
      if (x.nb[i] == kZero) continue;
      const std::uint32_t u = x.v[i], v = x.v[(i + 1) % 3];
      bool fails;
      if (x.edge_state[i] != kUnknown) {
        fails = x.edge_state[i] == kFail;
        s2[i] = x.edge_s2[i];
      } else {
        fails = edge_fails(u, v, s2[i]);
        x.edge_state[i] = fails ? kFail : kPass;
        x.edge_s2[i] = float(s2[i]);
        s2[i] = x.edge_s2[i];  // as the cache holds it, so that every visit ranks alike
        if (x.nb[i] < kZero) {  // the neighbour would compute the same
          Face& n = faces_[x.nb[i]];
          const int j = slot_of(n, u, v);
          n.edge_state[j] = x.edge_state[i], n.edge_s2[j] = x.edge_s2[i];
        }
      }
      // Too long (max_edge): the longest such edge. Otherwise the failing edge that deviates
      // most, an edge of the input triangle before an inner one (ties: lower welded key): far
      // from the origin in hyperbolic space this picks the tangential edges, which the
      // exponential map bends, over the radial ones (2.6x fewer triangles than "the longest
      // failing edge" on the floors benchmark scene).
      if (fails && !stuck[i]) {
        const bool too_long = ctx_.too_long(p4_[u], p4_[v]);
        const double score = too_long ? length2(u, v) : s2[i];
        const int rank = too_long ? 2 : inner_edge(i) ? 0 : 1;
        if (rank > worst_rank ||
            (rank == worst_rank &&
             (score > worst_s2 || (score == worst_s2 && edge_key(u, v) < worst_key)))) {
          worst = i, worst_rank = rank;
          worst_s2 = score, worst_key = edge_key(u, v);
        }
      }
    }
    if (worst >= 0 && worst_rank < 2 && x.depth >= kSliverDepth) {
      // A sliver is cut at its longest edge, passing or not. An edge's deviation is measured at
      // its midpoint; an edge bent in an S (its midpoint on the geodesic, its pieces off it:
      // far beyond the injective radius in elliptic space) passes, while a face along it fails
      // at a short edge again and again, each cut leaving a thinner face next to it (the
      // runaway on floors far out in elliptic space).
      const Vec3 &p0 = pos_[x.v[0]], &p1 = pos_[x.v[1]], &p2 = pos_[x.v[2]];
      const Vec3 e[3] = {p1 - p0, p2 - p1, p0 - p2};
      const double l2[3] = {dot(e[0], e[0]), dot(e[1], e[1]), dot(e[2], e[2])};
      const int longest = l2[0] >= l2[1] ? (l2[0] >= l2[2] ? 0 : 2) : (l2[1] >= l2[2] ? 1 : 2);
      if (longest != worst && x.nb[longest] != kZero && !stuck[longest]) {
        const Vec3 n = cross(e[0], e[2]);
        if (dot(n, n) < kSliverHeight2 * l2[longest] * l2[longest]) {
          worst = longest;
          worst_rank = inner_edge(longest) ? 0 : 1;
        }
      }
    }
    if (worst >= 0) {
      if (split_across_first(f, worst)) {
        queue(f);
        return;
      }
      if (worst_rank < 2 && flip(f, worst)) return;
      if (first_phase_ && worst_rank == 0) {
        defer(f);
        return;
      }
      if (worst_rank < 2) {
        // Another failing edge of the face that a flip removes.
        int other[2], n = 0;
        for (int i = 0; i < 3; ++i)
          if (i != worst && x.nb[i] != kZero && faces_[f].edge_state[i] == kFail) other[n++] = i;
        if (n == 2 && faces_[f].edge_s2[other[1]] > faces_[f].edge_s2[other[0]]) std::swap(other[0], other[1]);
        for (int k = 0; k < n; ++k)
          if (flip(f, other[k])) return;
      }
      if (split(f, worst)) return;
      // float32 cannot split it: accept the edge as it is.
      ++precision_limited_;
      stuck[worst] = true;
      faces_[f].edge_state[worst] = kStuck;
      continue;
    }
    double dev = std::max({s2[0], s2[1], s2[2]});
    const bool degenerate = x.v[0] == x.v[1] || x.v[1] == x.v[2] || x.v[0] == x.v[2];
    if (!degenerate && ctx_.g != Geometry::euclidean) {
      const double c = ctx_.centroid_s2(pos_[x.v[0]], pos_[x.v[1]], pos_[x.v[2]], p4_[x.v[0]],
                                        p4_[x.v[1]], p4_[x.v[2]]);
      if (c > ctx_.tolerance_s2 && first_phase_) {
        defer(f);
        return;
      }
      if (c > ctx_.tolerance_s2) {
        int order[3] = {0, 1, 2};
        std::sort(order, order + 3, [&](int a, int b) {
          const std::uint32_t a0 = x.v[a], a1 = x.v[(a + 1) % 3];
          return longer(a0, a1, length2(x.v[b], x.v[(b + 1) % 3]),
                        edge_key(x.v[b], x.v[(b + 1) % 3]));
        });
        {
          // First the edge whose midpoint split leaves the halves' centroids nearest their
          // planes (then the rest, longest first, should float32 not split it).
          double best = INFINITY;
          int pick = -1;
          for (const int i : order) {
            const std::uint32_t a = x.v[i], b = x.v[(i + 1) % 3], o = x.v[(i + 2) % 3];
            const Vec3 pm = blend_position(pos_[a], pos_[b], pos_[a], 0.5, 0.0);
            if (pm == pos_[a] || pm == pos_[b]) continue;
            const Point4 p4 = ctx_.port(pm);
            const double h =
                std::max(ctx_.centroid_s2(pos_[a], pm, pos_[o], p4_[a], p4, p4_[o]),
                         ctx_.centroid_s2(pm, pos_[b], pos_[o], p4, p4_[b], p4_[o]));
            if (h < best) best = h, pick = i;
          }
          if (pick >= 0) std::rotate(order, std::find(order, order + 3, pick), order + 3);
        }
        for (const int i : order)
          if (split(f, i)) return;
        ++precision_limited_;
      }
      dev = std::max(dev, c);
    }
    faces_[f].dev_s2 = float(dev);
    return;
  }
}

// Takes out vertices inside input triangles that refinement no longer needs: after the last
// split a vertex may sit where the triangles around it could be merged and still meet the
// tolerance (bisection places vertices one edge at a time, so a k x k pattern of pieces often
// ends with more inner vertices than it needs). Each removal retriangulates the vertex's ring
// (remove_vertex) or merges the vertex with a neighbour (collapse_edge), and saves two
// triangles. Rounds until none goes, then a flip sweep and again.
void Refiner::remove_vertices() {
  // Rounds: every new vertex, then the ring vertices of the ones removed (their rings changed).
  // The first round takes the vertices in the order of their first face, so that consecutive
  // rings lie close together in memory (in vertex order every ring walk misses the cache).
  convert_detail::HugeVector<std::uint32_t> face_at(pos_.size(), kBoundary);
  convert_detail::HugeVector<std::uint32_t> round, next;
  std::vector<std::uint8_t> listed(pos_.size(), 0);
  auto list = [&](std::uint32_t r) {
    if (r >= original_vertices_ && !listed[r]) listed[r] = 1, next.push_back(r);
  };
  for (std::uint32_t f = 0; f < faces_.size(); ++f)
    for (const std::uint32_t v : faces_[f].v)
      if (face_at[v] == kBoundary) face_at[v] = f, round.push_back(v);
  round.erase(std::remove_if(round.begin(), round.end(),
                             [&](std::uint32_t v) { return v < original_vertices_; }),
              round.end());
  // Rounds until no vertex goes; a vertex that cannot be removed may still be merged with a
  // neighbour (collapse_edge).
  auto rounds = [&] {
    while (!round.empty()) {
      next.clear();
      for (std::size_t i = 0; i < round.size(); ++i) {
        // As in run, on the next vertices' first faces (face_at itself further ahead).
        if (i + 2 * kPrefetchFace < round.size())
          __builtin_prefetch(&face_at[round[i + 2 * kPrefetchFace]]);
        if (i + kPrefetchFace < round.size() && face_at[round[i + kPrefetchFace]] != kBoundary)
          prefetch_face(face_at[round[i + kPrefetchFace]]);
        if (i + kPrefetchAround < round.size() && face_at[round[i + kPrefetchAround]] != kBoundary)
          prefetch_around(face_at[round[i + kPrefetchAround]]);
        const std::uint32_t v = round[i];
        listed[v] = 0;
        if (face_at[v] == kBoundary) continue;
        Ring r;
        if (!walk_ring(v, face_at[v], r) ||
            !(remove_vertex(v, r, face_at) || collapse_edge(v, r, face_at)))
          continue;
        for (int k = 0; k < removal_ring_size_; ++k) list(removal_ring_[k]);
      }
      std::sort(next.begin(), next.end());
      std::swap(round, next);
    }
  };
  for (int sweep = 0;; ++sweep) {
    rounds();
    if (sweep == kFlipSweeps) break;
    // Flips inside input triangles to diagonals that deviate less give the rings of their
    // corners another chance.
    next.clear();
    for (std::uint32_t f = 0; f < faces_.size(); ++f)
      for (int i = 0; i < 3; ++i) {
        if (faces_[f].dead || faces_[f].nb[i] >= kZero || faces_[f].nb[i] < f) continue;
        const std::uint32_t g = faces_[f].nb[i];
        if (!flip(f, i, true)) continue;
        for (const std::uint32_t h : {f, g})
          for (const std::uint32_t v : faces_[h].v) face_at[v] = h, list(v);
        break;
      }
    std::sort(next.begin(), next.end());
    std::swap(round, next);
    if (round.empty()) break;
  }
}

// The ring of `vertex`, walked from first_face; false unless the vertex lies inside one input
// triangle (its one wedge an inside wedge, every face of that origin) and every face around it is
// plain, with at most kMaxRing of them.
bool Refiner::walk_ring(std::uint32_t vertex, std::uint32_t first_face, Ring& r) const {
  int n = 0;
  const std::uint32_t origin = faces_[first_face].origin;
  std::uint32_t wedge = kBoundary, last_w = kBoundary;
  std::uint32_t f = first_face;
  do {
    if (n == kMaxRing) return false;
    const Face& x = faces_[f];
    int k = 0;
    while (k < 3 && x.v[k] != vertex) ++k;
    if (k == 3 || x.origin != origin) return false;
    if (n == 0) {
      wedge = x.w[k];
      if (!is_inside_wedge(wedge)) return false;
    } else if (x.w[k] != wedge || x.w[(k + 1) % 3] != last_w) {
      return false;
    }
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    r.star[n] = f, r.ring[n] = x.v[k1], r.ring_w[n] = x.w[k1];
    r.spoke[n] = x.edge_s2[k];
    r.outer[n] = {x.nb[k1], x.edge_state[k1], x.edge_s2[k1]};
    if (r.outer[n].nb == kZero) return false;
    last_w = x.w[k2];
    ++n;
    f = x.nb[k2];
    if (f >= kZero) return false;
  } while (f != first_face);
  if (n < 3 || last_w != r.ring_w[0]) return false;
  r.n = n, r.origin = origin, r.wedge = wedge;
  return true;
}

// Removes `vertex` if it lies inside one input triangle and its ring has a triangulation whose
// every new edge and triangle meets the tolerance (the best by max deviation, by dynamic
// programming over the ring polygon). The ring's own edges stay as they are.
bool Refiner::remove_vertex(std::uint32_t vertex, const Ring& r,
                            convert_detail::HugeVector<std::uint32_t>& face_at) {
  const int n = r.n;
  const std::uint32_t origin = r.origin, wedge = r.wedge;
  const std::uint32_t* const star = r.star;
  const std::uint32_t* const ring = r.ring;
  const std::uint32_t* const ring_w = r.ring_w;
  const float* const spoke = r.spoke;
  const Outer* const outer = r.outer;
  // A vertex whose every edge deviates more than kMinSpokeShare of the tolerance (about a third
  // of it: s2 grows with the square) has never been removable in the benchmark scenes: its ring's
  // diagonals are longer still. Skipping it saves the diagonals' measurements.
  const int apex = int(std::min_element(spoke, spoke + n) - spoke);  // the nearest ring vertex
  if (!(spoke[apex] < kMinSpokeShare * ctx_.tolerance_s2)) return false;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (ring[a] == ring[b]) return false;

  const Vec3 pv = pos_[vertex];
  Vec3 normal{0, 0, 0};
  for (int a = 0; a < n; ++a)
    normal = normal + cross(pos_[ring[a]] - pv, pos_[ring[(a + 1) % n]] - pv);
  const double area2 = std::sqrt(dot(normal, normal));  // twice the ring's area
  if (!(area2 > 0)) return false;
  normal = normal * (1 / area2);

  // s2 of diagonal (a, b), a < b, measured once: NaN unknown, INFINITY failing.
  double diag[kMaxRing][kMaxRing];
  for (auto& row : diag)
    for (double& d : row) d = NAN;
  auto diagonal = [&](int a, int b) {
    if (b == a + 1 || (a == 0 && b == n - 1)) return 0.0;  // a ring edge: it stays
    double& d = diag[a][b];
    if (std::isnan(d)) {
      double s2 = 0;
      d = edge_fails(ring[a], ring[b], s2) ? INFINITY : s2;
    }
    return d;
  };
  // The triangles whose centroid was found too far from its plane (rare: the DP ranks by edges
  // alone, and the chosen triangles' centroids are measured afterwards).
  std::uint32_t rejected[4];
  int n_rejected = 0;
  auto code = [](int a, int c, int b) { return std::uint32_t(a | c << 8 | b << 16); };
  auto triangle = [&](int a, int c, int b) {  // a < c < b, the ring's orientation
    const Vec3 &pa = pos_[ring[a]], &pc = pos_[ring[c]], &pb = pos_[ring[b]];
    if (!(dot(cross(pc - pa, pb - pa), normal) > kMinRemovalShare * area2)) return double(INFINITY);
    for (int r = 0; r < n_rejected; ++r)
      if (rejected[r] == code(a, c, b)) return double(INFINITY);
    const double e = std::max({diagonal(a, c), diagonal(c, b), diagonal(a, b)});
    return e > ctx_.tolerance_s2 ? double(INFINITY) : e;
  };
  // best[a][b]: the least max edge deviation of a triangulation of ring[a..b]; pick: its apex.
  double best[kMaxRing][kMaxRing];
  std::int8_t pick[kMaxRing][kMaxRing];
  struct Tri {
    int c[3];
  };
  Tri tris[kMaxRing];
  double centroid[kMaxRing];
  int n_tris = 0;
  auto centroid_of = [&](int a, int b, int c) {
    return ctx_.centroid_s2(pos_[ring[a]], pos_[ring[b]], pos_[ring[c]], p4_[ring[a]],
                            p4_[ring[b]], p4_[ring[c]]);
  };
  // First the fan from the nearest ring vertex (the edge collapse onto it): n - 3 diagonals,
  // and it is what takes out a vertex that a split placed close to another. Then the DP.
  auto fan = [&] {
    n_tris = 0;
    for (int i = 1; i + 1 < n; ++i) {
      const int b = (apex + i) % n, c = (apex + i + 1) % n;
      const int lo = std::min({apex, b, c}), hi = std::max({apex, b, c});
      const int mid = apex + b + c - lo - hi;
      if (!(triangle(lo, mid, hi) <= ctx_.tolerance_s2)) return false;
      tris[n_tris] = {{apex, b, c}};
      centroid[n_tris] = centroid_of(apex, b, c);
      if (centroid[n_tris] > ctx_.tolerance_s2) return false;
      ++n_tris;
    }
    return true;
  };
  const bool fanned = fan();
  for (; !fanned;) {
    for (int a = 0; a + 1 < n; ++a) best[a][a + 1] = 0;
    for (int len = 2; len < n; ++len)
      for (int a = 0; a + len < n; ++a) {
        const int b = a + len;
        best[a][b] = INFINITY, pick[a][b] = -1;
        for (int c = a + 1; c < b; ++c) {
          const double sub = std::max(best[a][c], best[c][b]);
          if (!(sub < best[a][b])) continue;
          const double cost = std::max(sub, triangle(a, c, b));
          if (cost < best[a][b]) best[a][b] = cost, pick[a][b] = std::int8_t(c);
        }
      }
    if (!(best[0][n - 1] <= ctx_.tolerance_s2)) return false;
    n_tris = 0;
    int stack[kMaxRing][2], top = 0;
    stack[top][0] = 0, stack[top][1] = n - 1, ++top;
    while (top > 0) {
      --top;
      const int a = stack[top][0], b = stack[top][1];
      if (b - a < 2) continue;
      const int c = pick[a][b];
      tris[n_tris++] = {{a, c, b}};
      stack[top][0] = a, stack[top][1] = c, ++top;
      stack[top][0] = c, stack[top][1] = b, ++top;
    }
    int failed = -1;
    for (int t = 0; t < n_tris && failed < 0; ++t) {
      const int a = tris[t].c[0], c = tris[t].c[1], b = tris[t].c[2];
      centroid[t] = centroid_of(a, c, b);
      if (centroid[t] > ctx_.tolerance_s2) failed = t;
    }
    if (failed < 0) break;
    if (n_rejected == 4) return false;
    rejected[n_rejected++] = code(tris[failed].c[0], tris[failed].c[1], tris[failed].c[2]);
  }

  // The new faces take the first n - 2 slots of the star; the last two die.
  std::int8_t diag_face[kMaxRing][kMaxRing];  // the first new face holding diagonal (a, b)
  std::int8_t diag_slot[kMaxRing][kMaxRing];
  for (auto& row : diag_face)
    for (auto& d : row) d = -1;
  for (int t = 0; t < n_tris; ++t) {
    const std::uint32_t id = star[t];
    Face F{};
    F.origin = origin;
    F.touched = 1;
    double dev = 0;
    for (int k = 0; k < 3; ++k) F.v[k] = ring[tris[t].c[k]], F.w[k] = ring_w[tris[t].c[k]];
    for (int k = 0; k < 3; ++k) {
      int a = tris[t].c[k], b = tris[t].c[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      const int ring_edge = b == a + 1 ? a : (a == 0 && b == n - 1) ? n - 1 : -1;
      if (ring_edge >= 0) {
        const Outer& o = outer[ring_edge];
        F.nb[k] = o.nb, F.edge_state[k] = o.state, F.edge_s2[k] = o.s2;
        relink(o.nb, ring[a], ring[b], star[ring_edge], id);
      } else {
        F.edge_state[k] = kPass, F.edge_s2[k] = float(diag[a][b]);
        if (diag_face[a][b] < 0) {
          diag_face[a][b] = std::int8_t(t), diag_slot[a][b] = std::int8_t(k);
          F.nb[k] = kBoundary;  // linked when the other face comes
        } else {
          const std::uint32_t other = star[diag_face[a][b]];
          F.nb[k] = other;
          faces_[other].nb[diag_slot[a][b]] = id;
        }
      }
      dev = std::max(dev, double(F.edge_s2[k]));
    }
    F.dev_s2 = float(std::max(dev, centroid[t]));
    faces_[id] = F;
    for (const std::uint32_t v : F.v) face_at[v] = id;
  }
  for (int t = n_tris; t < n; ++t) faces_[star[t]].dead = 1;
  face_at[vertex] = kBoundary;
  new_wedges_[wedge - original_wedges_].vertex = kRemovedVertex;
  ++removed_vertices_;
  removal_ring_size_ = n;
  std::copy(ring, ring + n, removal_ring_);
  return true;
}

// The largest s2 of the fan's spokes and triangle centroids while every one meets the
// tolerance, else INFINITY (also where a triangle holds less than kMinRemovalShare of the ring's
// area, turned over or a sliver, or a spoke is longer than max_edge). The longest spokes are
// measured first: they fail first.
double Refiner::measure_fan(std::uint32_t self, const FanRing& ring, const Vec3& p,
                            Fan& fan) const {
  fan.p = p;
  const int nu = ring.n;
  int by_length[kMaxMerged];
  double length[kMaxMerged];
  for (int k = 0; k < nu; ++k) {
    const Vec3 &pa = ring.pos[k], &pb = ring.pos[k + 1 == nu ? 0 : k + 1];
    if (p == pa || !(dot(cross(pa - p, pb - p), ring.normal) > kMinRemovalShare * ring.area2))
      return INFINITY;
    length[k] = dot(pa - p, pa - p);
    int j = k;
    for (; j > 0 && length[by_length[j - 1]] < length[k]; --j) by_length[j] = by_length[j - 1];
    by_length[j] = k;
  }
  fan.p4 = ctx_.port(p);
  double worst = 0;
  for (int j = 0; j < nu; ++j) {
    // In edge_fails' order: self's index against the ring vertex's.
    const int k = by_length[j];
    double s2 = 0;
    const bool fails = self < ring.id[k]
                           ? ctx_.segment_fails(p, ring.pos[k], fan.p4, ring.p4[k], s2)
                           : ctx_.segment_fails(ring.pos[k], p, ring.p4[k], fan.p4, s2);
    if (fails) return INFINITY;
    fan.spoke[k] = float(s2);
    worst = std::max(worst, s2);
  }
  for (int k = 0; k < nu; ++k) {
    const int k1 = k + 1 == nu ? 0 : k + 1;
    const double s2 =
        ctx_.centroid_s2(p, ring.pos[k], ring.pos[k1], fan.p4, ring.p4[k], ring.p4[k1]);
    if (s2 > ctx_.tolerance_s2) return INFINITY;
    fan.face[k] = float(s2);
    worst = std::max(worst, s2);
  }
  return worst;
}

// Takes out `vertex` where removal cannot: merges it with an inner ring neighbour w into one
// vertex at a new place, the fan from there over their two rings together (an edge collapse to
// a point of its own). A removal keeps the ring as it is, so a vertex whose ring needs one vertex
// inside, only elsewhere, stays; w moved there frees it. The new place is the first of a few
// candidates whose every new edge and triangle meets the tolerance. w keeps its wedge: inside an
// input triangle the attributes follow from the position (barycentric, see run()).
bool Refiner::collapse_edge(std::uint32_t vertex, const Ring& rv,
                            convert_detail::HugeVector<std::uint32_t>& face_at) {
  const int n = rv.n;
  // Nearest neighbours first (by spoke deviation, stable): the likeliest to go.
  int order[kMaxRing];
  for (int a = 0; a < n; ++a) {
    int j = a;
    for (; j > 0 && rv.spoke[order[j - 1]] > rv.spoke[a]; --j) order[j] = order[j - 1];
    order[j] = a;
  }
  for (int oi = 0; oi < n; ++oi) {
    const int a = order[oi];
    const std::uint32_t w = rv.ring[a];
    if (w < original_vertices_) continue;
    if (!(rv.spoke[a] < kMaxCollapseSpoke * ctx_.tolerance_s2)) break;
    Ring rw;  // of the same origin: it starts at a face of v's
    if (!walk_ring(w, rv.star[a], rw)) continue;
    const int m = rw.n;
    int b = 0;  // vertex in w's ring
    while (b < m && rw.ring[b] != vertex) ++b;
    if (b == m || rw.ring[(b + m - 1) % m] != rv.ring[(a + 1) % n] ||
        rw.ring[(b + 1) % m] != rv.ring[(a + n - 1) % n])
      continue;
    // The merged ring: v's ring from after w round to before it, then w's ring from after
    // r[a - 1] round to before r[a + 1]. Merged edge k is the outer edge of face slot[k], and the
    // new face on it takes that slot, so the faces outside keep their links.
    const int nu = n + m - 4;
    FanRing fr;
    fr.n = nu;
    std::uint32_t* const ring = fr.id;
    std::uint32_t ring_w[kMaxMerged], slot[kMaxMerged + 2];
    Outer outer[kMaxMerged];
    for (int k = 0; k < n - 1; ++k)
      ring[k] = rv.ring[(a + 1 + k) % n], ring_w[k] = rv.ring_w[(a + 1 + k) % n];
    for (int k = 0; k < m - 3; ++k)
      ring[n - 1 + k] = rw.ring[(b + 2 + k) % m], ring_w[n - 1 + k] = rw.ring_w[(b + 2 + k) % m];
    for (int k = 0; k < nu; ++k) {
      const bool of_v = k < n - 2;
      const int i = of_v ? (a + 1 + k) % n : (b + 1 + k - (n - 2)) % m;
      slot[k] = of_v ? rv.star[i] : rw.star[i];
      outer[k] = of_v ? rv.outer[i] : rw.outer[i];
    }
    slot[nu] = rv.star[a], slot[nu + 1] = rv.star[(a + n - 1) % n];  // the faces of edge (v, w)
    bool distinct = true;
    for (int i = 0; i < nu && distinct; ++i)
      for (int j = i + 1; j < nu; ++j) distinct = distinct && ring[i] != ring[j];
    if (!distinct) continue;
    for (int k = 0; k < nu; ++k) fr.pos[k] = pos_[ring[k]], fr.p4[k] = p4_[ring[k]];
    const Vec3 pv = pos_[vertex], pw = pos_[w];
    Vec3 normal{0, 0, 0}, centre{0, 0, 0};
    for (int k = 0; k < nu; ++k) {
      normal = normal + cross(fr.pos[k] - pv, fr.pos[k + 1 == nu ? 0 : k + 1] - pv);
      centre = centre + fr.pos[k] * (1.0 / nu);
    }
    fr.area2 = std::sqrt(dot(normal, normal));
    if (!(fr.area2 > 0)) continue;
    fr.normal = normal * (1 / fr.area2);
    // The first candidate that passes: the edge's midpoint, the merged ring's centroid, v's place
    // (w's would be a fan of the removal, which failed), halfway from either end to the
    // centroid, the edge's quarters.
    const Vec3 places[7] = {blend_position(pv, pw, pv, 0.5, 0.0),
                            blend_position(centre, centre, centre, 0.0, 0.0), pv,
                            blend_position(pv, centre, pv, 0.5, 0.0),
                            blend_position(pw, centre, pw, 0.5, 0.0),
                            blend_position(pv, pw, pv, 0.25, 0.0),
                            blend_position(pv, pw, pv, 0.75, 0.0)};
    Fan best;
    bool found = false;
    for (const Vec3& p : places)
      if ((found = measure_fan(w, fr, p, best) <= ctx_.tolerance_s2)) break;
    if (!found) continue;

    // Face k = (w, ring[k], ring[k + 1]) takes slot k; the last two slots die.
    pos_[w] = best.p, p4_[w] = best.p4;
    for (int k = 0; k < nu; ++k) {
      const std::uint32_t id = slot[k];
      const int prev = (k + nu - 1) % nu, nxt = (k + 1) % nu;
      Face F{};
      F.origin = rv.origin;
      F.touched = 1;
      F.v[0] = w, F.v[1] = ring[k], F.v[2] = ring[nxt];
      F.w[0] = rw.wedge, F.w[1] = ring_w[k], F.w[2] = ring_w[nxt];
      F.nb[0] = slot[prev], F.edge_state[0] = kPass, F.edge_s2[0] = best.spoke[k];
      F.nb[1] = outer[k].nb, F.edge_state[1] = outer[k].state, F.edge_s2[1] = outer[k].s2;
      F.nb[2] = slot[nxt], F.edge_state[2] = kPass, F.edge_s2[2] = best.spoke[nxt];
      F.dev_s2 = std::max({best.face[k], F.edge_s2[0], F.edge_s2[1], F.edge_s2[2]});
      faces_[id] = F;
    }
    for (int k = 0; k < nu; ++k) face_at[ring[k]] = slot[k];
    faces_[slot[nu]].dead = 1, faces_[slot[nu + 1]].dead = 1;
    face_at[w] = slot[0];
    face_at[vertex] = kBoundary;
    new_wedges_[rv.wedge - original_wedges_].vertex = kRemovedVertex;
    ++merged_vertices_;
    removal_ring_size_ = nu;
    std::copy(ring, ring + nu, removal_ring_);
    return true;
  }
  return false;
}

RefineResult Refiner::run() {
  check_budget();
  // Rounds: every face, then the faces the previous round touched.
  convert_detail::HugeVector<std::uint32_t> round(faces_.size());
  for (std::uint32_t f = 0; f < faces_.size(); ++f) round[f] = f, faces_[f].queued = 1;
  first_phase_ = true;
  for (;;) {
    while (!round.empty()) {
      next_.clear();
      for (std::size_t i = 0; i < round.size(); ++i) {
        // Memory-bound without (22% of the time on the far floor).
        if (i + kPrefetchFace < round.size()) prefetch_face(round[i + kPrefetchFace]);
        if (i + kPrefetchAround < round.size()) prefetch_around(round[i + kPrefetchAround]);
        const std::uint32_t f = round[i];
        faces_[f].queued = 0;
        process(f);
      }
      std::swap(round, next_);
    }
    if (!first_phase_) break;
    first_phase_ = false;
    // Deferred faces in order, once each (a face may have been deferred several times).
    round.clear();
    for (const std::uint32_t f : deferred_)
      if (!faces_[f].queued) faces_[f].queued = 1, round.push_back(f);
    deferred_ = {};
  }
  if (compact_) remove_vertices();

  // Leaders' faces by origin, for the followers.
  const std::uint32_t n_origins = face_base_.back();
  convert_detail::HugeVector<std::uint32_t> start(n_origins + 1, 0);
  for (std::size_t f = 0; f < faces_.size(); ++f) start[faces_[f].origin + 1] += !faces_[f].dead;
  for (std::uint32_t i = 0; i < n_origins; ++i) start[i + 1] += start[i];
  convert_detail::HugeVector<std::uint32_t> order(faces_.size());  // live faces by origin
  {
    convert_detail::HugeVector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t f = 0; f < faces_.size(); ++f)
      if (!faces_[f].dead) order[fill[faces_[f].origin]++] = f;
    order.resize(start[n_origins]);
  }
  RefineResult result;
  double max_s2 = 0;
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (!faces_[f].dead) max_s2 = std::max(max_s2, double(faces_[f].dev_s2));
  result.max_deviation = ctx_.distance_of(max_s2) * params_.radius;
  result.precision_limited_edges = precision_limited_;
  result.nonmanifold_edges = nonmanifold_edges_;
  result.degenerate_faces = degenerate_faces_;
  result.duplicate_faces = duplicate_faces_;
  result.removed_vertices = removed_vertices_;
  result.merged_vertices = merged_vertices_;

  // Output faces: (origin, corner wedges); followers repeat their leader's faces with their own
  // wedges (new ones where their corners differ) and their own orientation.
  // Faces beyond faces_ (the followers' copies); face f >= faces_.size() is extra[f - size].
  convert_detail::HugeVector<std::uint32_t> out_origin;
  convert_detail::HugeVector<std::array<std::uint32_t, 3>> out_w;
  for (const Follower& fl : followers_) {
    std::uint32_t corner_of[3][2];  // welded vertex -> follower wedge
    for (int k = 0; k < 3; ++k) corner_of[k][0] = wedge_vertex_[fl.w[k]], corner_of[k][1] = fl.w[k];
    std::unordered_map<std::uint32_t, std::uint32_t> mapped;
    auto map = [&](auto&& self, std::uint32_t w) -> std::uint32_t {
      if (w < original_wedges_) {
        for (const auto& c : corner_of)
          if (c[0] == wedge_vertex_[w]) return c[1];
        return w;
      }
      if (const auto it = mapped.find(w); it != mapped.end()) return it->second;
      const NewWedge nw = new_wedges_[w - original_wedges_];
      std::uint32_t id = w;
      if (nw.parent_v == kInsideTriangle) {
        // Inside the leader's triangle: a blend of the follower's own corners, unless they are
        // the leader's.
        bool same = true;
        for (const std::uint32_t c : corners_of_origin(nw.parent_u))
          same = same && self(self, c) == c;
        if (!same) {
          id = original_wedges_ + std::uint32_t(new_wedges_.size());
          new_wedges_.push_back({fl.origin, kInsideTriangle, nw.vertex, 0.0f});
          wedge_vertex_.push_back(nw.vertex);
        }
        mapped.emplace(w, id);
        return id;
      }
      const std::uint32_t mu = self(self, nw.parent_u), mv = self(self, nw.parent_v);
      if (mu != nw.parent_u || mv != nw.parent_v) {
        id = original_wedges_ + std::uint32_t(new_wedges_.size());
        new_wedges_.push_back({mu, mv, nw.vertex, nw.t});
        wedge_vertex_.push_back(nw.vertex);
      }
      mapped.emplace(w, id);
      return id;
    };
    // Same orientation as the leader's original corners, or reversed?
    const std::size_t lp = std::upper_bound(face_base_.begin(), face_base_.end(), fl.leader_origin) -
                           face_base_.begin() - 1;
    const std::size_t lt = std::size_t(fl.leader_origin - face_base_[lp]) * 3;
    std::uint32_t lv[3];
    for (int k = 0; k < 3; ++k) lv[k] = wedge_vertex_[wedge_base_[lp] + patches_[lp].indices[lt + k]];
    const std::uint32_t fv0 = corner_of[0][0], fv1 = corner_of[1][0];
    bool reversed = true;
    for (int k = 0; k < 3; ++k)
      if (lv[k] == fv0 && lv[(k + 1) % 3] == fv1) reversed = false;
    for (std::uint32_t i = start[fl.leader_origin]; i < start[fl.leader_origin + 1]; ++i) {
      const Face& x = faces_[order[i]];
      std::array<std::uint32_t, 3> w;
      if (!x.touched) {
        w = {fl.w[0], fl.w[1], fl.w[2]};
      } else {
        for (int k = 0; k < 3; ++k) w[k] = map(map, x.w[k]);
        if (reversed) std::swap(w[1], w[2]);
      }
      out_origin.push_back(fl.origin);
      out_w.push_back(w);
    }
  }
  // Grouped by the face they came from (counting sort on the origin): untouched faces come out
  // exactly as they were given, refined ones in place of their origin.
  const std::uint32_t n_faces = std::uint32_t(faces_.size());
  auto origin_of = [&](std::uint32_t f) { return f < n_faces ? faces_[f].origin : out_origin[f - n_faces]; };
  auto corners_of = [&](std::uint32_t f) {
    return f < n_faces ? std::array<std::uint32_t, 3>{faces_[f].w[0], faces_[f].w[1], faces_[f].w[2]}
                       : out_w[f - n_faces];
  };
  // Without followers the leaders' grouping is the output's.
  convert_detail::HugeVector<std::uint32_t> out_start, out_order;
  if (!out_origin.empty()) {
    const std::uint32_t total = n_faces + std::uint32_t(out_origin.size());
    out_start.assign(n_origins + 1, 0);
    auto live = [&](std::uint32_t f) { return f >= n_faces || !faces_[f].dead; };
    for (std::uint32_t f = 0; f < total; ++f) out_start[origin_of(f) + 1] += live(f);
    for (std::uint32_t i = 0; i < n_origins; ++i) out_start[i + 1] += out_start[i];
    out_order.resize(out_start[n_origins]);
    convert_detail::HugeVector<std::uint32_t> fill(out_start.begin(), out_start.end() - 1);
    for (std::uint32_t f = 0; f < total; ++f)
      if (live(f)) out_order[fill[origin_of(f)]++] = f;
  } else {
    out_start.swap(start);
    out_order.swap(order);
  }

  // Per patch: local vertex ids (originals, then new wedges in creation order).
  result.patches.resize(patches_.size());
  convert_detail::HugeVector<std::uint32_t> wedge_patch(new_wedges_.size());
  {
    std::vector<std::size_t> per_patch(patches_.size(), 0);
    for (std::size_t k = 0; k < new_wedges_.size(); ++k) {
      wedge_patch[k] = patch_of_new(new_wedges_[k], wedge_patch);
      if (new_wedges_[k].vertex != kRemovedVertex) ++per_patch[wedge_patch[k]];
    }
    for (std::size_t p = 0; p < patches_.size(); ++p) {
      result.patches[p].new_vertices.reserve(per_patch[p]);
      result.patches[p].new_positions.reserve(per_patch[p]);
    }
  }
  convert_detail::HugeVector<std::uint32_t> local(new_wedges_.size());
  for (std::size_t k = 0; k < new_wedges_.size(); ++k) {
    const NewWedge& nw = new_wedges_[k];
    if (nw.vertex == kRemovedVertex) continue;
    const std::uint32_t p = wedge_patch[k];
    RefinedPatch& out = result.patches[p];
    const std::uint32_t base = wedge_base_[p];
    auto to_local = [&](std::uint32_t wedge) {
      return wedge < original_wedges_ ? wedge - base : local[wedge - original_wedges_];
    };
    local[k] = std::uint32_t(patches_[p].positions.size() + out.new_vertices.size());
    VertexRecipe r;
    if (nw.parent_v == kInsideTriangle) {
      // Barycentric coordinates of the point in its input triangle (has_area_: not degenerate).
      const std::array<std::uint32_t, 3> c = corners_of_origin(nw.parent_u);
      const Vec3 a = pos_[wedge_vertex_[c[0]]];
      const Vec3 e0 = pos_[wedge_vertex_[c[1]]] - a, e1 = pos_[wedge_vertex_[c[2]]] - a;
      const Vec3 d = pos_[nw.vertex] - a;
      const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1);
      const double d20 = dot(d, e0), d21 = dot(d, e1), den = d00 * d11 - d01 * d01;
      for (int j = 0; j < 3; ++j) r.parent[j] = c[j] - base;
      r.w1 = (d11 * d20 - d01 * d21) / den;
      r.w2 = (d00 * d21 - d01 * d20) / den;
    } else {
      r.parent[0] = r.parent[2] = to_local(nw.parent_u);
      r.parent[1] = to_local(nw.parent_v);
      r.w1 = double(nw.t);
    }
    out.new_vertices.push_back(r);
    out.new_positions.push_back(pos_[nw.vertex]);
  }
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    RefinedPatch& out = result.patches[p];
    const std::uint32_t base = wedge_base_[p];
    const std::uint32_t first = out_start[face_base_[p]], last = out_start[face_base_[p + 1]];
    out.indices.reserve(std::size_t(last - first) * 3);
    for (std::uint32_t i = first; i < last; ++i)
      for (const std::uint32_t wedge : corners_of(out_order[i]))
        out.indices.push_back(wedge < original_wedges_ ? wedge - base
                                                       : local[wedge - original_wedges_]);
  }
  return result;
}

}  // namespace

RefineResult refine_uniform(std::span<const Patch> patches, const RefineParams& params);

RefineResult refine_triangles(std::span<const Patch> patches, const RefineParams& params,
                              Refine mode) {
  if (!(params.radius > 0) || !(params.tolerance > 0))
    throw Error("refinement needs a positive radius and tolerance");
  for (const Patch& p : patches) {
    if (p.indices.size() % 3 != 0)
      throw Error("refinement: a triangle list has " + std::to_string(p.indices.size()) +
                  " indices, not a multiple of 3");
    for (const std::uint32_t i : p.indices)
      if (i >= p.positions.size())
        throw Error("refinement: index " + std::to_string(i) + " is out of range (" +
                    std::to_string(p.positions.size()) + " vertices)");
  }
  if (mode == Refine::uniform) return refine_uniform(patches, params);
  if (mode == Refine::none) {
    RefineResult r;
    r.patches.resize(patches.size());
    for (std::size_t i = 0; i < patches.size(); ++i)
      r.patches[i].indices.assign(patches[i].indices.begin(), patches[i].indices.end());
    return r;
  }
  Refiner refiner(patches, params, mode == Refine::compact);
  return refiner.run();
}

}  // namespace curvify
