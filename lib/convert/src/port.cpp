#include "port.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "curvify/curved_space.h"
#include "curvify/parallel.h"

namespace curvify::convert_detail {

std::ptrdiff_t first_non_finite(const AccessorData& d, unsigned threads) {
  if (d.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT) return -1;
  const std::size_t k = std::size_t(d.components());
  const float* f = reinterpret_cast<const float*>(d.bytes.data());
  auto first = [](std::ptrdiff_t& a, std::ptrdiff_t b) {
    if (a < 0) a = b;
  };
  return parallel_reduce(
      threads, d.count, std::size_t(1) << 16, std::ptrdiff_t(-1),
      [&](std::ptrdiff_t& found, std::size_t i) {
        if (found >= 0) return;
        for (std::size_t c = 0; c < k; ++c)
          if (!std::isfinite(f[i * k + c])) found = std::ptrdiff_t(i);
      },
      first);
}

namespace {

constexpr std::size_t kChunk = 4096;
constexpr double kFloatEpsilon = 6e-8;  // float32: 24 bits (math.md, Precision)

void store(const Isometry* frame_inverse, std::span<const Vec4> in, float* out) {
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Vec4 v = frame_inverse ? frame_inverse->m * in[i] : in[i];
    out[i * 4] = float(v.x), out[i * 4 + 1] = float(v.y), out[i * 4 + 2] = float(v.z),
            out[i * 4 + 3] = float(v.w);
  }
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The reader refuses non-finite input, but baking node scales into float data (meshes.cpp)
// and the exponential map (cosh of a large distance) can overflow float or double for finite
// huge inputs. Such a file stops here, naming the primitive, instead of being written with
// infinities that no reader takes back.
void require_finite_source(const Converter& c, const tinygltf::Primitive& p,
                           const std::string& where) {
  // Every accessor checked as a task of its own; the first failure in attribute order is told.
  std::vector<std::pair<std::string, int>> checks;
  for (const auto& [name, acc] : p.attributes) checks.push_back({name, acc});
  for (std::size_t t = 0; t < p.targets.size(); ++t)
    for (const auto& [name, acc] : p.targets[t])
      checks.push_back({"morph target " + std::to_string(t) + " " + name, acc});
  std::vector<std::ptrdiff_t> first(checks.size(), -1);
  const std::size_t vertices = c.scene.accessor(p.attributes.at("POSITION")).count;
  parallel_for(threads_for(c.options.threads, vertices), checks.size(), [&](std::size_t k) {
    if (checks[k].second >= 0)
      first[k] = first_non_finite(c.scene.accessor(checks[k].second), c.options.threads);
  });
  for (std::size_t k = 0; k < checks.size(); ++k)
    if (first[k] >= 0)
      c.fail(where + ": " + checks[k].first + " " + std::to_string(first[k]) +
             " exceeds float's range once the node transforms are baked in (coordinates "
             "too large to port)");
}

// The primitive's bounding box (source units; empty for no vertices: +inf, -inf).
std::pair<Vec3, Vec3> bounding_box(const Converter& c, const AccessorData& P) {
  using Box = std::pair<Vec3, Vec3>;
  auto grow = [](Box& b, const Vec3& lo, const Vec3& hi) {
    b.first = {std::min(b.first.x, lo.x), std::min(b.first.y, lo.y), std::min(b.first.z, lo.z)};
    b.second = {std::max(b.second.x, hi.x), std::max(b.second.y, hi.y), std::max(b.second.z, hi.z)};
  };
  return parallel_reduce(
      c.options.threads, P.count, kChunk,
      Box{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}},
      [&](Box& b, std::size_t i) {
        const Vec3 p = read_vec3(P, i);
        grow(b, p, p);
      },
      [&](Box& b, const Box& piece) { grow(b, piece.first, piece.second); });
}

// The primitive's frame F (docs/format.md, section 4): a translation to its bounding-box centre
// where that keeps the stored coordinates small (world placement: wherever the centre is not the
// origin; object placement: where the box does not hold the node's origin).
std::optional<Isometry> frame_for(const Converter& c, const Vec3& lo, const Vec3& hi) {
  const Vec3 centre = (lo + hi) * 0.5;
  const double half = length(hi - lo) * 0.5;
  const bool use = c.placement == Placement::world ? !(centre == Vec3{}) : length(centre) > half;
  if (!use) return std::nullopt;
  return translation(c.g, exp_map(c.g, centre / c.radius));
}

// The ported vertices (in the frame, when frame_inverse is given) written in place into p4, n4
// and t4, in pieces of kChunk vertices on c.options.threads threads; each piece writes its own
// range of the outputs and its own extremes of w. Returns the extremes (w_min, w_max): how far
// the stored points reach.
std::pair<double, double> port_vertices(const Converter& c, const AccessorData& P,
                                        const AccessorData* N, const AccessorData* T,
                                        const Isometry* frame_inverse, AccessorData& p4,
                                        AccessorData& n4, AccessorData& t4) {
  const std::size_t n = P.count;
  const double inv_r = 1.0 / c.radius;
  const std::size_t pieces = (n + kChunk - 1) / kChunk;
  std::vector<double> piece_w_max(pieces, -INFINITY), piece_w_min(pieces, INFINITY);
  parallel_ranges(c.options.threads, n, kChunk, [&](std::size_t start, std::size_t end) {
    thread_local std::vector<Vec3> xs(kChunk), dirs(kChunk);
    thread_local std::vector<Vec4> pts(kChunk), vecs(kChunk);
    const std::size_t m = end - start;
    for (std::size_t i = 0; i < m; ++i) xs[i] = read_vec3(P, start + i) * inv_r;
    const std::span<const Vec3> x(xs.data(), m);
    if (N) {
      for (std::size_t i = 0; i < m; ++i) dirs[i] = read_vec3(*N, start + i);
      port_points_and_normals(c.g, x, std::span(dirs.data(), m), pts, vecs);
      store(frame_inverse, std::span(vecs.data(), m), float_data(n4) + start * 4);
    } else {
      port_points(c.g, x, pts);
    }
    float* stored = float_data(p4) + start * 4;
    store(frame_inverse, std::span(pts.data(), m), stored);
    if (T) {
      for (std::size_t i = 0; i < m; ++i) dirs[i] = read_vec3(*T, start + i);
      port_points_and_tangents(c.g, x, std::span(dirs.data(), m), pts, vecs);
      store(frame_inverse, std::span(vecs.data(), m), float_data(t4) + start * 4);
    }
    double w_max = -INFINITY, w_min = INFINITY;
    for (std::size_t i = 0; i < m; ++i) {
      const double w = stored[i * 4 + 3];
      w_max = std::max(w_max, w), w_min = std::min(w_min, w);
    }
    piece_w_max[start / kChunk] = w_max, piece_w_min[start / kChunk] = w_min;
  });
  double w_max = -INFINITY, w_min = INFINITY;
  for (std::size_t k = 0; k < pieces; ++k)
    w_max = std::max(w_max, piece_w_max[k]), w_min = std::min(w_min, piece_w_min[k]);
  return {w_min, w_max};
}

// Warnings where the stored numbers cannot keep the accuracy the file is measured against:
// float32 at the farthest stored point (local_max, curved distance from the frame), double in
// the frame inverse of a distant hyperbolic primitive.
void warn_of_precision(Converter& c, const std::string& where, const std::optional<Isometry>& frame,
                       double local_max) {
  // float32 rounds each coordinate by 6e-8 of its size. A drawn hyperbolic point at distance
  // D (coordinates ~cosh D) moves by about 6e-8 cosh^2 D: the relative errors of x and w
  // change the ray x/w that the GPU projects, and the metric stretches that by cosh^2 D
  // (measured: D = 5 gives 5e-4; math.md's 6e-8 e^D holds for one coordinate, not the ray).
  const double reference =
      c.tolerance > 0 ? c.tolerance
                      : kDefaultRelativeTolerance * std::max(length(c.box_max - c.box_min), 1e-30);
  const double float_error =
      kFloatEpsilon * (c.g == Geometry::hyperbolic ? std::pow(std::cosh(local_max), 2) : 1.0) *
      c.radius;
  if (float_error > reference)
    c.warn(where + ": stored 4D coordinates reach curved distance " + std::to_string(local_max) +
           " from their frame, where float32 keeps only about " + std::to_string(float_error) +
           " (source units), more than " + std::to_string(reference) +
           (c.placement == Placement::object ? "; world placement adds frames"
                                             : "; use a larger radius"));
  if (frame && c.g == Geometry::hyperbolic) {
    // The frame inverse is applied in double to points with coordinates ~e^D.
    const double d = distance(c.g, origin(), *frame * origin());
    const double double_error = 1.1e-16 * std::exp(2 * (d + local_max)) * c.radius;
    if (double_error > reference)
      c.warn(where + ": the primitive lies at curved distance " + std::to_string(d) +
             "; even double precision keeps its frame-relative coordinates only to about " +
             std::to_string(double_error) + " (source units); use a larger radius");
  }
}

Converter::Ported compute(Converter& c, int pos, int nrm, int tan, const std::string& where) {
  const AccessorData& P = c.scene.accessor(pos);
  const std::size_t n = P.count;
  const AccessorData* N = nrm >= 0 ? &c.scene.accessor(nrm) : nullptr;
  const AccessorData* T = tan >= 0 ? &c.scene.accessor(tan) : nullptr;
  if (N && (N->count != n || N->components() != 3))
    c.fail(where + ": NORMAL does not match POSITION");
  if (T && (T->count != n || T->components() != 4))
    c.fail(where + ": TANGENT does not match POSITION");

  const auto [lo, hi] = bounding_box(c, P);
  Converter::Ported out;
  const Isometry* frame_inverse = nullptr;
  Isometry inv;
  if (n > 0) out.frame = frame_for(c, lo, hi);
  if (out.frame) {
    inv = inverse(c.g, *out.frame);
    frame_inverse = &inv;
  }
  // Written in place into the accessors' bytes: no temporary copies of a million vertices.
  // The three arrays are allocated (and zeroed, their pages faulted in) as tasks of their own.
  AccessorData p4, n4, t4;
  parallel_for(threads_for(c.options.threads, n), 3, [&](std::size_t k) {
    if (k == 0) p4 = float_accessor(TINYGLTF_TYPE_VEC4, n);
    if (k == 1 && N) n4 = float_accessor(TINYGLTF_TYPE_VEC4, n);
    if (k == 2 && T) t4 = float_accessor(TINYGLTF_TYPE_VEC4, n);
  });
  const auto [w_min, w_max] = port_vertices(c, P, N, T, frame_inverse, p4, n4, t4);
  // The distance of the farthest stored point from the origin: acosh(w) (H), acos(w) (S),
  // and for flat space the extent of the stored coordinates.
  double local_max = 0;
  if (n > 0) {
    if (c.g == Geometry::hyperbolic)
      local_max = std::acosh(std::max(1.0, w_max));
    else if (c.g != Geometry::euclidean)
      local_max = std::acos(std::clamp(w_min, -1.0, 1.0));
  }
  warn_of_precision(c, where, out.frame, local_max);
  if (out.frame)
    for (const double v : out.frame->m.m)
      if (!std::isfinite(v))
        c.fail(where + ": coordinates too large to port (bounding-box centre at |c| = " +
               number(length((lo + hi) * 0.5)) + ", radius " + number(c.radius) +
               "): its frame is not finite");
  const std::pair<const char*, const AccessorData*> ported[] = {{curved_space::kPosition4D, &p4},
                                                                {curved_space::kNormal4D, &n4},
                                                                {curved_space::kTangent4D, &t4}};
  for (const auto& [name, data] : ported)
    if (const std::ptrdiff_t i = first_non_finite(*data, c.options.threads); i >= 0)
      c.fail(where + ": coordinates too large to port (|x| up to " +
             number(std::max(length(lo), length(hi))) + ", radius " + number(c.radius) +
             "): " + name + " " + std::to_string(i) + " is not finite in float");
  out.position4d = c.scene.add_accessor(std::move(p4));
  if (N) out.normal4d = c.scene.add_accessor(std::move(n4));
  if (T) out.tangent4d = c.scene.add_accessor(std::move(t4));
  return out;
}

}  // namespace

void port_primitive(Converter& c, const MeshUnit& u, int prim) {
  tinygltf::Primitive& p = c.doc.meshes[u.mesh].primitives[prim];
  const std::string where =
      "meshes[" + std::to_string(u.mesh) + "].primitives[" + std::to_string(prim) + "]";
  auto find = [&](const char* name) {
    const auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
  };
  require_finite_source(c, p, where);
  const auto key = std::make_tuple(find("POSITION"), find("NORMAL"), find("TANGENT"));
  auto it = c.ported.find(key);
  const bool fresh = it == c.ported.end();
  if (fresh)
    it = c.ported
             .emplace(key, compute(c, std::get<0>(key), std::get<1>(key), std::get<2>(key), where))
             .first;
  const Converter::Ported& ported = it->second;
  p.attributes[curved_space::kPosition4D] = ported.position4d;
  if (ported.normal4d >= 0) p.attributes[curved_space::kNormal4D] = ported.normal4d;
  if (ported.tangent4d >= 0) p.attributes[curved_space::kTangent4D] = ported.tangent4d;
  curved_space::set_primitive_frame(
      p, ported.frame ? std::optional<Mat4>(ported.frame->m) : std::nullopt);

  // How far the scene reaches (curved units), per node that draws it: only the w row of
  // C F matters, w = cosh d (H) or cos d (S; elliptic measured on S^3 so that pi/2 shows).
  const AccessorData& p4 = c.scene.accessor(ported.position4d);
  std::vector<int> nodes = u.nodes;
  if (nodes.empty()) nodes.push_back(-1);
  for (const int node : nodes) {
    if (!c.measured.insert({ported.position4d, node}).second) continue;
    Isometry q = node >= 0 ? c.curved_world[node] : Isometry{};
    if (ported.frame) q = q * *ported.frame;
    double reach = 0;
    const unsigned threads = c.options.threads;
    auto larger = [](double& a, double b) { a = std::max(a, b); };
    auto smaller = [](double& a, double b) { a = std::min(a, b); };
    if (c.g == Geometry::euclidean) {
      reach = parallel_reduce(
          threads, p4.count, kChunk, 0.0,
          [&](double& r, std::size_t i) {
            r = std::max(r, length((q.m * read_vec4(p4, i)).xyz()));
          },
          larger);
    } else {
      const double r0 = q.m(3, 0), r1 = q.m(3, 1), r2 = q.m(3, 2), r3 = q.m(3, 3);
      auto w_of = [&](std::size_t i) {
        const Vec4 v = read_vec4(p4, i);
        return r0 * v.x + r1 * v.y + r2 * v.z + r3 * v.w;
      };
      const double w_max =
          c.g != Geometry::hyperbolic
              ? -INFINITY
              : parallel_reduce(
                    threads, p4.count, kChunk, -double(INFINITY),
                    [&](double& w, std::size_t i) { w = std::max(w, w_of(i)); }, larger);
      const double w_min =
          c.g == Geometry::hyperbolic
              ? INFINITY
              : parallel_reduce(
                    threads, p4.count, kChunk, double(INFINITY),
                    [&](double& w, std::size_t i) { w = std::min(w, w_of(i)); }, smaller);
      if (p4.count > 0)
        reach = c.g == Geometry::hyperbolic ? std::acosh(std::max(1.0, w_max))
                                            : std::acos(std::clamp(w_min, -1.0, 1.0));
    }
    c.max_curved_distance = std::max(c.max_curved_distance, reach);
  }
}

}  // namespace curvify::convert_detail
