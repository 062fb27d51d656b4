// Refinement of line primitives by the edge criterion of triangles (math.md): a segment is
// bisected while its midpoint's image is farther than the tolerance from the geodesic segment
// (or the segment is longer than max_edge). Uniform mode splits every segment of the primitive
// into the same number of parts. The primitive keeps its mode (LINES, LINE_STRIP, LINE_LOOP).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <tuple>
#include <unordered_map>

#include "convert_internal.h"

namespace curvify {

namespace {

using convert_detail::DeviationContext;
using convert_detail::edge_key;

class LineRefiner {
 public:
  LineRefiner(std::span<const Vec3> positions, const RefineParams& params, RefinedLines& out)
      : positions_(positions),
        params_(params),
        ctx_(convert_detail::deviation_measure(params)),
        out_(out) {}

  Vec3 position(std::uint32_t v) const {
    return v < positions_.size() ? positions_[v] : out_.new_positions[v - positions_.size()];
  }

  // Appends the vertices strictly between a and b to `seq`, in order from a to b.
  void subdivide(std::uint32_t a, std::uint32_t b, std::vector<std::uint32_t>& seq, int depth) {
    std::uint32_t lo = a, hi = b;
    const Vec3 pa = position(a), pb = position(b);
    if (std::make_tuple(pb.x, pb.y, pb.z, b) < std::make_tuple(pa.x, pa.y, pa.z, a))
      std::swap(lo, hi);
    const Vec3 plo = position(lo), phi = position(hi);
    const Point4 qlo = ctx_.port(plo), qhi = ctx_.port(phi);
    double dev = 0;
    const bool fails = ctx_.segment_fails(plo, phi, qlo, qhi, dev);
    const Vec3 pm = blend_position(plo, phi, plo, 0.5, 0.0);
    if (!fails || depth > 60 || pm == plo || pm == phi) {
      out_.max_deviation = std::max(out_.max_deviation, ctx_.distance_of(dev) * params_.radius);
      return;
    }
    const std::uint64_t key = (std::uint64_t(lo) << 32) | hi;
    auto it = midpoints_.find(key);
    std::uint32_t m;
    if (it != midpoints_.end()) {
      m = it->second;
    } else {
      m = std::uint32_t(positions_.size() + out_.new_vertices.size());
      VertexRecipe r;
      r.parent[0] = r.parent[2] = lo, r.parent[1] = hi, r.w1 = 0.5;
      out_.new_vertices.push_back(r);
      out_.new_positions.push_back(pm);
      midpoints_.emplace(key, m);
      if (out_.new_vertices.size() > params_.max_triangles)
        convert_detail::throw_over_triangle_budget("line refinement", params_.max_triangles,
                                                   "vertices");
    }
    subdivide(a, m, seq, depth + 1);
    seq.push_back(m);
    subdivide(m, b, seq, depth + 1);
  }

  int uniform_parts(std::span<const std::array<std::uint32_t, 2>> segments) {
    auto meets = [&](int n, double& max_dev) {
      max_dev = 0;
      for (const auto& s : segments) {
        Vec3 a = positions_[s[0]], b = positions_[s[1]];
        if (std::make_tuple(b.x, b.y, b.z) < std::make_tuple(a.x, a.y, a.z)) std::swap(a, b);
        Vec3 prev = a;
        for (int k = 1; k <= n; ++k) {
          const Vec3 next = k == n ? b : blend_position(a, b, a, double(k) / n, 0.0);
          double d;
          if (ctx_.segment_fails(prev, next, ctx_.port(prev), ctx_.port(next), d)) return false;
          max_dev = std::max(max_dev, d);
          prev = next;
        }
      }
      return true;
    };
    double dev = 0;
    int n = 1;
    while (!meets(n, dev)) {
      n = n < 8 ? n + 1 : n + n / 8;
      if (double(n) * segments.size() > double(params_.max_triangles))
        convert_detail::throw_over_triangle_budget("uniform line refinement", params_.max_triangles,
                                                   "segments");
    }
    out_.max_deviation = ctx_.distance_of(dev) * params_.radius;
    return n;
  }

  // The points strictly inside segment a -> b for n parts (uniform mode).
  void uniform_points(std::uint32_t a, std::uint32_t b, int n, std::vector<std::uint32_t>& seq) {
    if (n <= 1) return;
    std::uint32_t lo = a, hi = b;
    const Vec3 pa = position(a), pb = position(b);
    const bool flip = std::make_tuple(pb.x, pb.y, pb.z) < std::make_tuple(pa.x, pa.y, pa.z);
    if (flip) std::swap(lo, hi);
    const std::uint64_t key = (std::uint64_t(lo) << 32) | hi;
    auto it = midpoints_.find(key);
    std::uint32_t first;
    if (it != midpoints_.end()) {
      first = it->second;
    } else {
      first = std::uint32_t(positions_.size() + out_.new_vertices.size());
      for (int k = 1; k < n; ++k) {
        VertexRecipe r;
        r.parent[0] = r.parent[2] = lo, r.parent[1] = hi, r.w1 = double(k) / n;
        out_.new_vertices.push_back(r);
        out_.new_positions.push_back(
            blend_position(position(lo), position(hi), position(lo), r.w1, 0.0));
      }
      midpoints_.emplace(key, first);
    }
    for (int k = 1; k < n; ++k) seq.push_back(first + std::uint32_t(flip ? n - 1 - k : k - 1));
  }

 private:
  std::span<const Vec3> positions_;
  const RefineParams params_;
  DeviationContext ctx_;
  RefinedLines& out_;
  std::unordered_map<std::uint64_t, std::uint32_t> midpoints_;
};

}  // namespace

RefinedLines refine_lines(std::span<const Vec3> positions, std::span<const std::uint32_t> indices,
                          int mode, const RefineParams& params, Refine refine) {
  for (const std::uint32_t i : indices)
    if (i >= positions.size())
      throw Error("line refinement: index " + std::to_string(i) + " is out of range (" +
                  std::to_string(positions.size()) + " vertices)");
  RefinedLines out;
  // The segments, in order.
  std::vector<std::array<std::uint32_t, 2>> segments;
  if (mode == TINYGLTF_MODE_LINE) {
    for (std::size_t i = 0; i + 1 < indices.size(); i += 2)
      segments.push_back({indices[i], indices[i + 1]});
  } else if (mode == TINYGLTF_MODE_LINE_STRIP || mode == TINYGLTF_MODE_LINE_LOOP) {
    for (std::size_t i = 0; i + 1 < indices.size(); ++i)
      segments.push_back({indices[i], indices[i + 1]});
    if (mode == TINYGLTF_MODE_LINE_LOOP && indices.size() > 2)
      segments.push_back({indices.back(), indices.front()});
  } else {
    throw Error("line refinement: mode " + std::to_string(mode) + " is not a line mode");
  }
  if (refine == Refine::none ||
      (params.geometry == Geometry::euclidean && !std::isfinite(params.max_edge))) {
    out.indices.assign(indices.begin(), indices.end());
    return out;
  }
  LineRefiner r(positions, params, out);
  const int parts = refine == Refine::uniform ? r.uniform_parts(segments) : 0;
  std::vector<std::uint32_t> inner;
  auto between = [&](std::uint32_t a, std::uint32_t b) {
    inner.clear();
    if (refine == Refine::uniform)
      r.uniform_points(a, b, parts, inner);
    else
      r.subdivide(a, b, inner, 0);
  };
  if (mode == TINYGLTF_MODE_LINE) {
    for (const auto& s : segments) {
      between(s[0], s[1]);
      std::uint32_t prev = s[0];
      for (const std::uint32_t v : inner)
        out.indices.push_back(prev), out.indices.push_back(v), prev = v;
      out.indices.push_back(prev), out.indices.push_back(s[1]);
    }
  } else {
    if (!indices.empty()) out.indices.push_back(indices[0]);
    for (std::size_t k = 0; k < segments.size(); ++k) {
      between(segments[k][0], segments[k][1]);
      out.indices.insert(out.indices.end(), inner.begin(), inner.end());
      // A loop's closing segment ends where it started: the loop closes itself.
      if (!(mode == TINYGLTF_MODE_LINE_LOOP && k + 1 == segments.size() && indices.size() > 2))
        out.indices.push_back(segments[k][1]);
    }
  }
  return out;
}

}  // namespace curvify
