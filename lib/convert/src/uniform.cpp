// Uniform refinement, the baseline that adaptive refinement is measured against: every edge of
// a surface is split into the same number n of parts (each triangle into n^2), n the smallest
// that makes every triangle meet the tolerance and max_edge. Points on an edge are computed
// from its lower welded endpoint, so both faces of a welded edge get the same points.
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

struct Face {
  std::uint32_t w[3];  // global wedges
};

class Uniform {
 public:
  Uniform(std::span<const Patch> patches, const RefineParams& params)
      : params_(params), ctx_(convert_detail::deviation_measure(params)) {
    std::vector<Vec3> all;
    for (const Patch& p : patches) {
      base_.push_back(std::uint32_t(all.size()));
      all.insert(all.end(), p.positions.begin(), p.positions.end());
      face_base_.push_back(std::uint32_t(faces_.size()));
      for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3)
        faces_.push_back({{base_.back() + p.indices[t], base_.back() + p.indices[t + 1],
                           base_.back() + p.indices[t + 2]}});
    }
    base_.push_back(std::uint32_t(all.size()));
    face_base_.push_back(std::uint32_t(faces_.size()));
    positions_ = all;
    std::vector<Vec3> welded;
    vertex_ = convert_detail::weld_positions(all, welded);
  }

  // Grid point (i, j) of face f for n parts: c0 + i/n (c1 - c0) + j/n (c2 - c0), with points
  // on an edge taken from that edge's lower welded endpoint.
  struct GridPoint {
    std::uint32_t p0, p1, p2;  // wedges
    double w1, w2;
  };
  GridPoint grid_point(const Face& f, int n, int i, int j) const {
    const int k = n - i - j;
    auto edge = [&](std::uint32_t a, std::uint32_t b, int steps_from_a) -> GridPoint {
      // The point steps_from_a / n along a -> b, expressed from the lower welded endpoint.
      if (vertex_[a] < vertex_[b] || (vertex_[a] == vertex_[b] && a <= b))
        return {a, b, a, double(steps_from_a) / n, 0.0};
      return {b, a, b, double(n - steps_from_a) / n, 0.0};
    };
    if (i == 0 && j == 0) return {f.w[0], f.w[0], f.w[0], 0, 0};
    if (i == n) return {f.w[1], f.w[1], f.w[1], 0, 0};
    if (j == n) return {f.w[2], f.w[2], f.w[2], 0, 0};
    if (j == 0) return edge(f.w[0], f.w[1], i);
    if (k == 0) return edge(f.w[1], f.w[2], j);
    if (i == 0) return edge(f.w[0], f.w[2], j);
    return {f.w[0], f.w[1], f.w[2], double(i) / n, double(j) / n};
  }
  Vec3 position(const GridPoint& g) const {
    if (g.w1 == 0 && g.w2 == 0) return positions_[g.p0];
    return blend_position(positions_[g.p0], positions_[g.p1], positions_[g.p2], g.w1, g.w2);
  }

  template <typename Triangle>
  void for_each_sub_triangle(int n, Triangle&& triangle) const {
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        triangle(i, j, i + 1, j, i, j + 1);
        if (i + j < n - 1) triangle(i + 1, j, i + 1, j + 1, i, j + 1);
      }
  }

  // The largest deviation over all sub-triangles for n parts, or a value over the tolerance
  // as soon as one fails (fail_fast).
  bool meets(int n, double& max_dev) const {
    max_dev = 0;
    std::vector<Vec3> pos;
    std::vector<Point4> p4;
    const int stride = n + 1;
    for (const Face& f : faces_) {
      pos.assign(std::size_t(stride) * stride, Vec3{});
      p4.assign(pos.size(), Point4{});
      for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
          pos[i * stride + j] = position(grid_point(f, n, i, j));
          p4[i * stride + j] = ctx_.port(pos[i * stride + j]);
        }
      bool ok = true;
      for_each_sub_triangle(n, [&](int i0, int j0, int i1, int j1, int i2, int j2) {
        if (!ok) return;
        const int a = i0 * stride + j0, b = i1 * stride + j1, c = i2 * stride + j2;
        const int v[3] = {a, b, c};
        double d = 0;
        for (int e = 0; e < 3; ++e) {
          int x = v[e], y = v[(e + 1) % 3];
          // Canonical order, as adaptive refinement evaluates edges.
          if (std::make_tuple(pos[x].x, pos[x].y, pos[x].z) >
              std::make_tuple(pos[y].x, pos[y].y, pos[y].z))
            std::swap(x, y);
          double s;
          if (ctx_.segment_fails(pos[x], pos[y], p4[x], p4[y], s)) ok = false;
          d = std::max(d, s);
        }
        if (!(pos[a] == pos[b] || pos[b] == pos[c] || pos[a] == pos[c])) {
          const double cd = ctx_.centroid_s2(pos[a], pos[b], pos[c], p4[a], p4[b], p4[c]);
          if (cd > ctx_.tolerance_s2) ok = false;
          d = std::max(d, cd);
        }
        max_dev = std::max(max_dev, d);
      });
      if (!ok) return false;
    }
    max_dev = ctx_.distance_of(max_dev);
    return true;
  }

  RefineResult run() {
    // n = 1 first; then the estimate from the quadratic decay of the deviation, then search.
    double dev1 = 0;
    int n = 1;
    double max_dev = 0;
    if (!meets(1, dev1)) {
      // Failing early leaves dev1 as a lower bound; measure it fully for the estimate.
      dev1 = 0;
      for (const Face& f : faces_) {
        const Vec3 a = positions_[f.w[0]], b = positions_[f.w[1]], c = positions_[f.w[2]];
        dev1 = std::max(dev1, triangle_deviation(params_.geometry, params_.radius, a, b, c));
      }
      double longest = 0;
      if (std::isfinite(ctx_.max_edge))
        for (const Face& f : faces_)
          for (int e = 0; e < 3; ++e)
            longest = std::max(longest, distance(ctx_.g, ctx_.port(positions_[f.w[e]]),
                                                 ctx_.port(positions_[f.w[(e + 1) % 3]])));
      // Capped before the conversion to int (a tiny tolerance or max_edge gives counts beyond
      // it); check_budget refuses such a count anyway.
      auto parts = [](double k) { return int(std::min(1e6, std::ceil(k))); };
      n = std::max({2, parts(std::sqrt(dev1 / ctx_.tolerance)),
                    std::isfinite(ctx_.max_edge) ? parts(longest / ctx_.max_edge) : 1});
      check_budget(n);
      if (meets(n, max_dev)) {
        while (n > 2 && meets(n - 1, max_dev)) --n;
        meets(n, max_dev);
      } else {
        do {
          n += std::max(1, n / 16);
          check_budget(n);
        } while (!meets(n, max_dev));
      }
    } else {
      max_dev = dev1;
    }
    return build(n, max_dev);
  }

  void check_budget(int n) const {
    if (double(faces_.size()) * n * n > double(params_.max_triangles))
      convert_detail::throw_over_triangle_budget("uniform refinement", params_.max_triangles,
                                                 "triangles");
  }

  RefineResult build(int n, double max_dev) {
    RefineResult result;
    result.max_deviation = max_dev * params_.radius;
    const std::size_t n_patches = base_.size() - 1;
    result.patches.resize(n_patches);
    for (std::size_t p = 0; p < n_patches; ++p) {
      RefinedPatch& out = result.patches[p];
      const std::uint32_t base = base_[p], count = base_[p + 1] - base_[p];
      std::unordered_map<std::uint64_t, std::uint32_t> edge_points;  // wedge pair -> first
      auto local = [&](std::uint32_t wedge) { return wedge - base; };
      auto add = [&](const GridPoint& g) {
        VertexRecipe r;
        r.parent[0] = local(g.p0), r.parent[1] = local(g.p1), r.parent[2] = local(g.p2);
        r.w1 = g.w1, r.w2 = g.w2;
        out.new_vertices.push_back(r);
        out.new_positions.push_back(position(g));
        return std::uint32_t(count + out.new_vertices.size() - 1);
      };
      const int stride = n + 1;
      std::vector<std::uint32_t> ids(std::size_t(stride) * stride);
      for (std::uint32_t fi = face_base_[p]; fi < face_base_[p + 1]; ++fi) {
        const Face& f = faces_[fi];
        for (int i = 0; i <= n; ++i)
          for (int j = 0; i + j <= n; ++j) {
            const GridPoint g = grid_point(f, n, i, j);
            std::uint32_t id;
            if (g.w1 == 0 && g.w2 == 0) {
              id = local(g.p0);
            } else if (g.w2 == 0 && g.p2 == g.p0) {
              // An edge point: shared by faces with the same corner wedges on this edge.
              const std::uint64_t key = (std::uint64_t(g.p0) << 32) | g.p1;
              const int step = int(std::lround(g.w1 * n));
              auto it = edge_points.find(key);
              if (it == edge_points.end()) {
                std::uint32_t first = 0;
                for (int s = 1; s < n; ++s) {
                  const std::uint32_t v = add({g.p0, g.p1, g.p0, double(s) / n, 0.0});
                  if (s == 1) first = v;
                }
                it = edge_points.emplace(key, first).first;
              }
              id = it->second + std::uint32_t(step - 1);
            } else {
              id = add(g);
            }
            ids[i * stride + j] = id;
          }
        for_each_sub_triangle(n, [&](int i0, int j0, int i1, int j1, int i2, int j2) {
          out.indices.push_back(ids[i0 * stride + j0]);
          out.indices.push_back(ids[i1 * stride + j1]);
          out.indices.push_back(ids[i2 * stride + j2]);
        });
      }
    }
    return result;
  }

 private:
  const RefineParams params_;
  DeviationContext ctx_;
  std::vector<std::uint32_t> base_, face_base_;
  std::vector<Face> faces_;
  std::vector<Vec3> positions_;
  std::vector<std::uint32_t> vertex_;
};

}  // namespace

RefineResult refine_uniform(std::span<const Patch> patches, const RefineParams& params) {
  Uniform u(patches, params);
  return u.run();
}

}  // namespace curvify
