// Checks of docs/format.md on every vertex, node and triangle of a curved-space scene, and
// the distortion report. The deviation measure is the converter's own (convert.h), so the
// inspector and the refiner agree on what "within tolerance" means.
#include "curvify/inspect.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <set>

#include "curvify/curved_space.h"
#include "curvify/node_tree.h"
#include "inspect_internal.h"
#include "schema.h"

namespace curvify {
namespace {

using inspect_detail::Check;
using inspect_detail::euclidean_local;

Vec3 transform_point(const Mat4& m, const Vec3& p) {
  const Vec4 r = m * Vec4{p.x, p.y, p.z, 1.0};
  return {r.x, r.y, r.z};
}

double max_abs(const Vec4& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z), std::abs(v.w)});
}

double max_abs_entry(const Mat4& m) {
  double e = 0;
  for (double x : m.m) e = std::max(e, std::abs(x));
  return e;
}

Vec4 sub(const Vec4& a, const Vec4& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
}

std::vector<Vec3> read_vec3(const AccessorData& data) {
  std::vector<Vec3> out(data.count);
  for (std::size_t i = 0; i < data.count; ++i)
    out[i] = {data.get(i, 0), data.get(i, 1), data.get(i, 2)};
  return out;
}

std::vector<Vec4> read_vec4(const AccessorData& data) {
  std::vector<Vec4> out(data.count);
  for (std::size_t i = 0; i < data.count; ++i)
    out[i] = {data.get(i, 0), data.get(i, 1), data.get(i, 2), data.get(i, 3)};
  return out;
}

int attribute(const tinygltf::Primitive& prim, const char* name) {
  auto it = prim.attributes.find(name);
  return it == prim.attributes.end() ? -1 : it->second;
}

std::string mesh_label(const tinygltf::Model& doc, int mesh) {
  const std::string& name = doc.meshes[std::size_t(mesh)].name;
  return "mesh " + std::to_string(mesh) + (name.empty() ? "" : " (" + name + ")");
}

std::string node_label(const tinygltf::Model& doc, int node) {
  const std::string& name = doc.nodes[std::size_t(node)].name;
  return "node " + std::to_string(node) + (name.empty() ? "" : " (" + name + ")");
}

// Triangles (or segments) of a primitive as vertex index lists.
std::vector<std::uint32_t> primitive_indices(const Scene& scene, const tinygltf::Primitive& prim,
                                             std::size_t vertex_count) {
  if (prim.indices >= 0) return scene.accessor(prim.indices).to_indices();
  std::vector<std::uint32_t> out(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) out[i] = std::uint32_t(i);
  return out;
}

// check_normal_direction: which corners count (see there).
constexpr double kNormalSideMin = 0.2;
constexpr double kMinHeight = 0.02;

class Inspector {
 public:
  Inspector(const Scene& scene, const InspectOptions& options, InspectReport& report)
      : scene_(scene),
        doc_(scene.document),
        options_(options),
        report_(report),
        g_(report.geometry),
        R_(report.radius),
        L_(curvature_sign(report.geometry)) {}

  void run() {
    const bool object = report_.placement == "object";
    walk_nodes();
    for (int n = 0; n < int(doc_.nodes.size()); ++n) check_node(n, object);
    std::set<int> meshes_done;
    for (const auto& [node, worlds] : instances_) {
      const int mesh = doc_.nodes[std::size_t(node)].mesh;
      const bool first = meshes_done.insert(mesh).second;
      for (std::size_t p = 0; p < doc_.meshes[std::size_t(mesh)].primitives.size(); ++p)
        check_primitive(node, mesh, p, worlds.first, worlds.second, object, first);
    }
    for (Check* c :
         {&attributes_, &isometries_, &node_rule_, &frames_, &manifold_, &normals_, &tangents_,
          &placement_, &normal_rule_, &tangent_rule_, &normal_direction_, &tolerance_})
      report_.checks.push_back(c->finish());
    report_.checks.push_back(inspect_detail::check_extension_schema(doc_));
    if (options_.reference) {
      check_closed_meshes(*options_.reference);
      report_.checks.push_back(closed_.finish());
    }
    auto& d = report_.distortion;
    if (d.triangles) {
      d.mean_deviation = deviation_sum_ / double(d.triangles);
      d.mean_angle_change = angle_sum_ / double(3 * d.triangles);
    }
    if (d.edges) d.mean_length_ratio = ratio_sum_ / double(d.edges);
  }

 private:
  // Curved (C) and Euclidean (W) world matrices of every mesh node reached from a root (a node
  // on or below a cycle is reached by none).
  void walk_nodes() {
    const NodeTree tree = node_tree(doc_);
    std::vector<Mat4> curved(doc_.nodes.size()), euclid(doc_.nodes.size());
    for (const int n : tree.order) {
      const tinygltf::Node& node = doc_.nodes[std::size_t(n)];
      const int p = tree.parent[std::size_t(n)];
      const Mat4 local_c = curved_space::node_matrix(node).value_or(Mat4::identity());
      const Mat4 c = (p >= 0 ? curved[std::size_t(p)] : Mat4::identity()) * local_c;
      const Mat4 w = (p >= 0 ? euclid[std::size_t(p)] : Mat4::identity()) * euclidean_local(node);
      curved[std::size_t(n)] = c, euclid[std::size_t(n)] = w;
      if (node.mesh >= 0 && std::size_t(node.mesh) < doc_.meshes.size()) instances_[n] = {c, w};
    }
  }

  void check_node(int n, bool object) {
    const tinygltf::Node& node = doc_.nodes[std::size_t(n)];
    const std::optional<Mat4> m = curved_space::node_matrix(node);
    if (!m) {
      isometries_.fail(node_label(doc_, n) + ": no CURVIFY_curved_space.matrix of 16 numbers");
      return;
    }
    const double scale = std::max(1.0, max_abs_entry(*m));
    isometries_.record(check_isometry(g_, Isometry{*m}) / (scale * scale), 1e-9,
                       [&] { return node_label(doc_, n); });
    if (!object) return;
    // Object placement: M = T(exp(t/R)) Rot(r) from the rigid fallback TRS.
    const Mat4 w = euclidean_local(node);
    double rigid_error = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d += w(k, a) * w(k, b);
        rigid_error = std::max(rigid_error, std::abs(d - (a == b ? 1.0 : 0.0)));
      }
    if (rigid_error > 1e-5) {
      node_rule_.record(rigid_error, 1e-5,
                        [&] { return node_label(doc_, n) + ": fallback transform has scale"; });
      return;
    }
    Isometry rot;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) rot.m(a, b) = w(a, b);
    const Vec3 t{w(0, 3), w(1, 3), w(2, 3)};
    const Isometry expected = translation(g_, exp_map(g_, t / R_)) * rot;
    double diff = 0;
    for (int i = 0; i < 16; ++i)
      diff = std::max(diff, std::abs(expected.m.m[std::size_t(i)] - m->m[std::size_t(i)]));
    node_rule_.record(diff / scale, 1e-9, [&] { return node_label(doc_, n); });
  }

  void check_primitive(int node, int mesh, std::size_t p, const Mat4& C, const Mat4& W, bool object,
                       bool first_instance) {
    const tinygltf::Primitive& prim = doc_.meshes[std::size_t(mesh)].primitives[p];
    auto where = [&](std::size_t v) {
      return mesh_label(doc_, mesh) + ", primitive " + std::to_string(p) + ", vertex " +
             std::to_string(v) + " (via " + node_label(doc_, node) + ")";
    };
    const std::string prim_label = mesh_label(doc_, mesh) + ", primitive " + std::to_string(p);
    const int pos_i = attribute(prim, "POSITION"),
              p4_i = attribute(prim, curved_space::kPosition4D);
    if (pos_i < 0) return;  // nothing to draw
    if (p4_i < 0) {
      if (first_instance) attributes_.fail(prim_label + ": no _POSITION4D");
      return;
    }
    const std::vector<Vec3> P = read_vec3(scene_.accessor(pos_i));
    const std::vector<Vec4> p4 = read_vec4(scene_.accessor(p4_i));
    const int n_i = attribute(prim, "NORMAL"), n4_i = attribute(prim, curved_space::kNormal4D);
    const int t_i = attribute(prim, "TANGENT"), t4_i = attribute(prim, curved_space::kTangent4D);
    if (first_instance) {
      bool ok = p4.size() == P.size();
      ok = ok && (n_i < 0) == (n4_i < 0) && (t_i < 0) == (t4_i < 0);
      if (n4_i >= 0) ok = ok && scene_.accessor(n4_i).count == P.size();
      if (t4_i >= 0) ok = ok && scene_.accessor(t4_i).count == P.size();
      if (ok)
        attributes_.record(0, 0, [] { return std::string(); });
      else
        attributes_.fail(prim_label + ": 4D attributes missing or of another count than POSITION");
    }
    if (p4.size() != P.size()) return;

    Mat4 F = Mat4::identity();
    if (const std::optional<Mat4> f = curved_space::primitive_frame(prim)) {
      F = *f;
      if (first_instance) {
        const double s = std::max(1.0, max_abs_entry(F));
        frames_.record(check_isometry(g_, Isometry{F}) / (s * s), 1e-9, [&] { return prim_label; });
      }
    }
    const double tol = options_.float_tolerance;
    std::vector<Vec4> n4, t4;
    if (n4_i >= 0) n4 = read_vec4(scene_.accessor(n4_i));
    if (t4_i >= 0) t4 = read_vec4(scene_.accessor(t4_i));
    if (first_instance) {
      const bool flat = g_ == Geometry::euclidean;
      for (std::size_t v = 0; v < p4.size(); ++v) {
        const double m = std::max(1.0, max_abs(p4[v]));
        // Euclidean points are (x, y, z, 1) and vectors (x, y, z, 0), unit in xyz.
        const double on_manifold =
            flat ? std::abs(p4[v].w - 1) : std::abs(metric_dot(g_, p4[v], p4[v]) - L_);
        manifold_.record(on_manifold, tol * m * m, [&] { return where(v); });
        auto tangent_error = [&](const Vec4& x) {
          const double unit = std::abs(metric_dot(g_, x, x) - 1) / m;
          return std::max(flat ? std::abs(x.w) : std::abs(metric_dot(g_, p4[v], x)) / m, unit);
        };
        if (v < n4.size())
          normals_.record(tangent_error(n4[v]), tol * m * 4, [&] { return where(v); });
        if (v < t4.size())
          tangents_.record(tangent_error(t4[v]), tol * m * 4, [&] { return where(v); });
      }
    }
    // The placement rule: C F p4 = exp(X), X = P/R (object: independent of the node, so once
    // a mesh) or W P/R (world: once per instance).
    if (object && !first_instance) return;
    const Mat4 CF = object ? F : C * F;
    // Normals and tangents by the differential of the exponential map (version 2; version 1:
    // parallel transport from the origin, Eq. 30). World placement: normals by the inverse
    // transpose of W, tangents by W.
    std::vector<Vec3> N, T;
    if (n_i >= 0 && !n4.empty()) N = read_vec3(scene_.accessor(n_i));
    if (t_i >= 0 && !t4.empty()) T = read_vec3(scene_.accessor(t_i));
    std::vector<Vec3> X(P.size());
    for (std::size_t v = 0; v < P.size(); ++v) X[v] = object ? P[v] : transform_point(W, P[v]);
    const bool transported = report_.version < 2;
    auto check_rule = [&](Check& check, bool normal, const Vec3& euclidean, const Vec4& stored,
                          const Vec3& x, const Point4& at, double m, std::size_t v) {
      const double len = length(euclidean);
      if (!(len > 0)) return;  // zero-length input vectors have no direction to map
      const Tangent4 want = transported ? transport_from_origin(g_, at, euclidean / len)
                            : normal    ? surface_normal(g_, x / R_, euclidean)
                                        : surface_tangent(g_, x / R_, euclidean);
      check.record(max_abs(sub(CF * stored, want.v)) / m, options_.float_tolerance * 16,
                   [&] { return where(v) + (normal ? " normal" : " tangent"); });
    };
    for (std::size_t v = 0; v < P.size(); ++v) {
      const Point4 expected = exp_map(g_, X[v] / R_);
      const Vec4 stored = CF * p4[v];
      const double m = std::max(1.0, max_abs(expected.v));
      placement_.record(R_ * distance(g_, Point4{stored}, expected), R_ * tol * m,
                        [&] { return where(v); });
      if (v < N.size())
        check_rule(normal_rule_, true, object ? N[v] : inverse_transpose_apply(W, N[v]), n4[v],
                   X[v], expected, m, v);
      if (v < T.size())
        check_rule(tangent_rule_, false, object ? T[v] : linear_apply(W, T[v]), t4[v], X[v],
                   expected, m, v);
    }
    if (!N.empty())
      check_normal_direction(prim, P, N, n4, CF, object ? Mat4::identity() : W, prim_label);
    measure_surface(prim, P.size(), X, prim_label);
  }

  // The welded connectivity (OpenMesh, analyze_connectivity) of a mesh's triangle
  // primitives, by exact position.
  static Connectivity connectivity_of(const Scene& scene, int mesh) {
    std::vector<std::vector<Vec3>> positions;
    std::vector<std::vector<std::uint32_t>> indices;
    for (const auto& prim : scene.document.meshes[std::size_t(mesh)].primitives) {
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      const int pos = attribute(prim, "POSITION");
      if (mode != TINYGLTF_MODE_TRIANGLES || pos < 0) continue;
      positions.push_back(read_vec3(scene.accessor(pos)));
      indices.push_back(primitive_indices(scene, prim, positions.back().size()));
      for (const std::uint32_t i : indices.back())
        if (i >= positions.back().size()) return {};
    }
    std::vector<TriangleList> lists;
    for (std::size_t k = 0; k < positions.size(); ++k) lists.push_back({positions[k], indices[k]});
    return analyze_connectivity(lists);
  }

  void check_closed_meshes(const Scene& input) {
    const auto& in_nodes = input.document.nodes;
    for (std::size_t n = 0; n < in_nodes.size() && n < doc_.nodes.size(); ++n) {
      const int in_mesh = in_nodes[n].mesh, out_mesh = doc_.nodes[n].mesh;
      if (in_mesh < 0 || std::size_t(in_mesh) >= input.document.meshes.size()) continue;
      if (!connectivity_of(input, in_mesh).closed()) continue;
      if (out_mesh < 0 || std::size_t(out_mesh) >= doc_.meshes.size()) {
        closed_.fail(node_label(doc_, int(n)) + ": its closed input mesh is gone");
        continue;
      }
      const Connectivity out = connectivity_of(scene_, out_mesh);
      closed_.record(double(out.boundary_edges), 0, [&] {
        return node_label(doc_, int(n)) + ", " + mesh_label(doc_, out_mesh) + ": " +
               std::to_string(out.boundary_edges) + " boundary edges";
      });
    }
  }

  // Every stored normal must face the same side of the drawn triangles it belongs to as its
  // fallback normal faces the flat triangle: a converter that flips normals, or winds triangles
  // against them, fails here. The drawn triangle's normal is the 4D cross product of its points
  // (Eq. 18), raised with J. Only corners where the side is well defined count: the fallback
  // normal at least kNormalSideMin from the flat triangle's plane (cosine), and the triangle no
  // sliver (height at least kMinHeight of its longest edge). Elsewhere the map's distortion
  // (the drawn plane of a thin triangle may tilt about its long side by up to the deviation over
  // the height) or float rounding of a sliver's positions can put a right normal on either side.
  void check_normal_direction(const tinygltf::Primitive& prim, const std::vector<Vec3>& P,
                              const std::vector<Vec3>& N, const std::vector<Vec4>& n4,
                              const Mat4& CF, const Mat4& W, const std::string& label) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES) return;
    const std::vector<std::uint32_t> idx = primitive_indices(scene_, prim, P.size());
    const AccessorData& p4_data = scene_.accessor(attribute(prim, curved_space::kPosition4D));
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const std::uint32_t c[3] = {idx[t], idx[t + 1], idx[t + 2]};
      if (c[0] >= P.size() || c[1] >= P.size() || c[2] >= P.size()) continue;
      Vec3 x[3];
      Vec4 q[3];
      for (int k = 0; k < 3; ++k) {
        x[k] = transform_point(W, P[c[k]]);
        q[k] = CF * Vec4{p4_data.get(c[k], 0), p4_data.get(c[k], 1), p4_data.get(c[k], 2),
                         p4_data.get(c[k], 3)};
      }
      const Vec3 flat = cross(x[1] - x[0], x[2] - x[0]);
      const double flat_len = length(flat);
      const double longest2 =
          std::max({dot(x[1] - x[0], x[1] - x[0]), dot(x[2] - x[1], x[2] - x[1]),
                    dot(x[0] - x[2], x[0] - x[2])});
      // height / longest = |flat| / longest^2
      if (!(flat_len > kMinHeight * longest2)) continue;
      const Vec4 drawn = plane_through(g_, Point4{q[0]}, Point4{q[1]}, Point4{q[2]});
      if (drawn == Vec4{}) continue;
      for (int k = 0; k < 3; ++k) {
        const Vec3 n =
            normalize(W.m == Mat4::identity().m ? N[c[k]] : inverse_transpose_apply(W, N[c[k]]));
        const double flat_side = dot(n, flat) / flat_len;
        if (std::abs(flat_side) < kNormalSideMin) continue;
        const Vec4 stored = CF * n4[c[k]];
        const double drawn_side = metric_dot(g_, stored, drawn) /
                                  std::sqrt(std::max(1e-300, metric_dot(g_, drawn, drawn)));
        // The error is how far the stored normal is on the wrong side (0 when on the right one).
        const double error =
            (flat_side > 0) == (drawn_side > 0) ? 0.0 : std::abs(drawn_side) + std::abs(flat_side);
        normal_direction_.record(error, 0, [&] {
          return label + ", triangle " + std::to_string(t / 3) + ", vertex " + std::to_string(c[k]);
        });
      }
    }
  }

  static Vec3 linear_apply(const Mat4& W, const Vec3& v) {
    return {W(0, 0) * v.x + W(0, 1) * v.y + W(0, 2) * v.z,
            W(1, 0) * v.x + W(1, 1) * v.y + W(1, 2) * v.z,
            W(2, 0) * v.x + W(2, 1) * v.y + W(2, 2) * v.z};
  }

  static Vec3 inverse_transpose_apply(const Mat4& W, const Vec3& n) {
    // cofactor matrix of the 3x3 block: proportional to the inverse transpose, sign kept by det.
    const double a = W(0, 0), b = W(0, 1), c = W(0, 2), d = W(1, 0), e = W(1, 1), f = W(1, 2),
                 g = W(2, 0), h = W(2, 1), i = W(2, 2);
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    const double s = det < 0 ? -1.0 : 1.0;
    return Vec3{(e * i - f * h) * n.x + (f * g - d * i) * n.y + (d * h - e * g) * n.z,
                (c * h - b * i) * n.x + (a * i - c * g) * n.y + (b * g - a * h) * n.z,
                (b * f - c * e) * n.x + (c * d - a * f) * n.y + (a * e - b * d) * n.z} *
           s;
  }

  // Tolerance on every triangle and segment, and the distortion of lengths and angles.
  void measure_surface(const tinygltf::Primitive& prim, std::size_t vertex_count,
                       const std::vector<Vec3>& X, const std::string& label) {
    const std::vector<std::uint32_t> idx = primitive_indices(scene_, prim, vertex_count);
    const double limit = report_.tolerance >= 0 ? report_.tolerance * 1.001 + R_ * 1e-6 : 0;
    auto& d = report_.distortion;
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
      for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
        const std::uint32_t i0 = idx[t], i1 = idx[t + 1], i2 = idx[t + 2];
        if (i0 >= X.size() || i1 >= X.size() || i2 >= X.size()) continue;
        const Vec3 a = X[i0], b = X[i1], c = X[i2];
        const double dev = R_ * triangle_deviation(g_, R_, a, b, c);
        if (report_.tolerance >= 0)
          tolerance_.record(dev, limit,
                            [&] { return label + ", triangle " + std::to_string(t / 3); });
        ++d.triangles;
        deviation_sum_ += dev;
        d.max_deviation = std::max(d.max_deviation, dev);
        const Vec3 corners[3] = {a, b, c};
        for (int k = 0; k < 3; ++k) {
          measure_edge(corners[k], corners[(k + 1) % 3]);
          const double change =
              angle_change(corners[k], corners[(k + 1) % 3], corners[(k + 2) % 3]);
          angle_sum_ += change;
          d.max_angle_change = std::max(d.max_angle_change, change);
        }
      }
    } else if (prim.mode == TINYGLTF_MODE_LINE || prim.mode == TINYGLTF_MODE_LINE_STRIP ||
               prim.mode == TINYGLTF_MODE_LINE_LOOP) {
      std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
      if (prim.mode == TINYGLTF_MODE_LINE) {
        for (std::size_t s = 0; s + 1 < idx.size(); s += 2)
          segments.push_back({idx[s], idx[s + 1]});
      } else {
        for (std::size_t s = 0; s + 1 < idx.size(); ++s) segments.push_back({idx[s], idx[s + 1]});
        if (prim.mode == TINYGLTF_MODE_LINE_LOOP && idx.size() > 2)
          segments.push_back({idx.back(), idx.front()});
      }
      for (std::size_t s = 0; s < segments.size(); ++s) {
        const auto [i0, i1] = segments[s];
        if (i0 >= X.size() || i1 >= X.size()) continue;
        const double dev = R_ * segment_deviation(g_, R_, X[i0], X[i1]);
        if (report_.tolerance >= 0)
          tolerance_.record(dev, limit, [&] { return label + ", segment " + std::to_string(s); });
        measure_edge(X[i0], X[i1]);
      }
    }
  }

  void measure_edge(const Vec3& a, const Vec3& b) {
    const double flat = length(b - a);
    if (!(flat > 0)) return;
    const double curved = R_ * distance(g_, exp_map(g_, a / R_), exp_map(g_, b / R_));
    const double ratio = curved / flat;
    auto& d = report_.distortion;
    ++d.edges;
    ratio_sum_ += ratio;
    d.min_length_ratio = d.edges == 1 ? ratio : std::min(d.min_length_ratio, ratio);
    d.max_length_ratio = d.edges == 1 ? ratio : std::max(d.max_length_ratio, ratio);
  }

  // |curved angle - Euclidean angle| at corner a of triangle abc, degrees.
  double angle_change(const Vec3& a, const Vec3& b, const Vec3& c) const {
    const Vec3 u = b - a, v = c - a;
    const double lu = length(u), lv = length(v);
    if (!(lu > 0) || !(lv > 0)) return 0;
    const double flat = std::acos(std::clamp(dot(u, v) / (lu * lv), -1.0, 1.0));
    const Point4 pa = exp_map(g_, a / R_);
    const Tangent4 du = direction(g_, pa, exp_map(g_, b / R_)),
                   dv = direction(g_, pa, exp_map(g_, c / R_));
    const double nu = metric_norm(g_, du), nv = metric_norm(g_, dv);
    if (!(nu > 0) || !(nv > 0)) return 0;
    const double curved = std::acos(std::clamp(metric_dot(g_, du.v, dv.v) / (nu * nv), -1.0, 1.0));
    return std::abs(curved - flat) * 180.0 / std::numbers::pi;
  }

  const Scene& scene_;
  const tinygltf::Model& doc_;
  const InspectOptions& options_;
  InspectReport& report_;
  Geometry g_;
  double R_, L_;
  std::map<int, std::pair<Mat4, Mat4>> instances_;  // mesh node -> (C, W)
  double deviation_sum_ = 0, ratio_sum_ = 0, angle_sum_ = 0;

  Check attributes_{"attributes",
                    "every primitive has _POSITION4D (and _NORMAL4D/_TANGENT4D with "
                    "NORMAL/TANGENT), counts equal",
                    0, ""};
  Check isometries_{"node_isometries", "every node has an extension matrix M with M^T J M = J",
                    1e-9, "relative"};
  Check node_rule_{"node_placement",
                   "object placement: M = T(exp(t/R)) Rot(r) of the rigid fallback TRS", 1e-9,
                   "relative"};
  Check frames_{"frame_isometries", "every primitive frame F is an isometry", 1e-9, "relative"};
  Check manifold_{"points_on_manifold", "<p4,p4> = L for every stored point",
                  options_.float_tolerance, "relative"};
  Check normals_{"normals_tangent_unit", "<p4,n4> = 0 and <n4,n4> = 1 for every stored normal",
                 options_.float_tolerance * 4, "relative"};
  Check tangents_{"tangents_tangent_unit", "<p4,t4> = 0 and <t4,t4> = 1 for every stored tangent",
                  options_.float_tolerance * 4, "relative"};
  Check placement_{"placement_rule",
                   "C F p4 = exp(X / R) for every vertex (docs/format.md section 5)",
                   options_.float_tolerance, "source units"};
  Check normal_rule_{"normal_rule",
                     "C F n4 = T(exp(X/R)) normalize(N_r + N_perp / sigma) for every normal "
                     "(version 1: T(exp(X/R)) (N, 0))",
                     options_.float_tolerance * 16, "relative"};
  Check tangent_rule_{"tangent_rule",
                      "C F t4 = T(exp(X/R)) normalize(T_r + sigma T_perp) for every tangent "
                      "(version 1: T(exp(X/R)) (T, 0))",
                      options_.float_tolerance * 16, "relative"};
  Check normal_direction_{"normal_direction",
                          "every stored normal faces the same side of its drawn triangles as "
                          "NORMAL faces the flat ones",
                          0, "metric"};
  Check closed_{"closed_meshes",
                "every closed input mesh (of the reference scene) is drawn closed: no boundary "
                "edge by position",
                0, "edges"};
  Check tolerance_{"tolerance",
                   "every triangle and segment deviates at most `tolerance` (math.md measure)", 0,
                   "source units"};
};

}  // namespace

bool InspectReport::passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const InspectCheck& c) { return c.passed; });
}

InspectReport inspect_scene(const Scene& scene, const InspectOptions& options) {
  const tinygltf::Model& doc = scene.document;
  const std::string file =
      scene.source.empty() ? std::string("scene") : scene.source.filename().string();
  InspectReport report;
  report.file = scene.source.string();
  report.extensions_used = doc.extensionsUsed;
  const std::optional<curved_space::Root> root = curved_space::read_root(doc, file);
  if (!root)
    throw Error(file + ": not a curved-space file (no " + std::string(curved_space::kExtension) +
                " extension on the glTF root)");
  report.geometry = root->geometry;
  report.radius = root->radius;
  report.placement = std::string(placement_name(root->placement));
  report.mapping = "exponential";
  report.version = root->version;
  report.tolerance = root->tolerance.value_or(-1);

  std::size_t primitives = 0, triangles = 0, vertices = 0;
  for (const auto& mesh : doc.meshes)
    for (const auto& prim : mesh.primitives) {
      ++primitives;
      const int pos = attribute(prim, "POSITION");
      const std::size_t n = pos >= 0 ? scene.accessor(pos).count : 0;
      vertices += n;
      if (prim.mode == TINYGLTF_MODE_TRIANGLES)
        triangles += (prim.indices >= 0 ? scene.accessor(prim.indices).count : n) / 3;
    }
  report.counts = {{"nodes", doc.nodes.size()},
                   {"meshes", doc.meshes.size()},
                   {"primitives", primitives},
                   {"triangles", triangles},
                   {"vertices", vertices},
                   {"materials", doc.materials.size()},
                   {"textures", doc.textures.size()},
                   {"images", doc.images.size()},
                   {"animations", doc.animations.size()},
                   {"cameras", doc.cameras.size()},
                   {"lights", doc.lights.size()},
                   {"skins", doc.skins.size()}};
  Inspector(scene, options, report).run();
  for (InspectCheck& c : inspect_detail::inspect_animated(scene, *root, options.float_tolerance))
    report.checks.push_back(std::move(c));
  return report;
}

}  // namespace curvify
