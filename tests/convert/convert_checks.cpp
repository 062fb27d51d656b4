#include "convert_checks.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <tuple>

namespace curvify::test {

// --- checking -------------------------------------------------------------------------------

namespace {

const std::string kExt(curved_space::kExtension);

std::optional<Mat4> matrix_of(const tinygltf::Value& v) {
  if (!v.IsArray() || v.ArrayLen() != 16) return std::nullopt;
  Mat4 m;
  for (int i = 0; i < 16; ++i) m.m[i] = v.Get(i).GetNumberAsDouble();
  return m;
}

Vec4 read4(const AccessorData& d, std::size_t i) {
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2), d.get(i, 3)};
}
Vec3 read3(const AccessorData& d, std::size_t i) {
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2)};
}

double max_abs(const Vec4& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z), std::abs(v.w)});
}

// Euclidean fallback transform of a node: TRS (or matrix) as a 4x4.
Mat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    std::copy(n.matrix.begin(), n.matrix.end(), m.m.begin());
    return m;
  }
  Quat q;
  if (n.rotation.size() == 4) q = {n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]};
  Mat4 r = rotation(q).m;
  if (n.scale.size() == 3)
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) r(row, col) *= n.scale[col];
  if (n.translation.size() == 3)
    for (int row = 0; row < 3; ++row) r(row, 3) = n.translation[row];
  return r;
}

void fail(CheckResult& r, std::map<std::string, int>& counts, const std::string& kind,
          const std::string& what) {
  if (++counts[kind] <= 3) r.failures.push_back(kind + ": " + what);
}

// Morph targets (docs/format.md, section 4.1) of vertex i: the 4D position delta is tangent at
// p4 and p4 + delta projects onto the port of the fallback's target position; normal deltas give
// the mapped target normal.
void check_morph_targets(CheckResult& r, std::map<std::string, int>& counts, Geometry g, double R,
                         const tinygltf::Primitive& p, const Scene& s, const Mat4& W,
                         const Mat4& W_normal, const Mat4& CF, std::size_t i,
                         const std::string& where) {
  const AccessorData& P = s.accessor(p.attributes.at("POSITION"));
  const Vec4 p4 = read4(s.accessor(p.attributes.at("_POSITION4D")), i);
  const double scale = std::max(1.0, max_abs(p4));
  for (std::size_t k = 0; k < p.targets.size(); ++k) {
    const auto& t = p.targets[k];
    const std::string at = where + " target " + std::to_string(k) + " vertex " + std::to_string(i);
    const bool moves = t.count("POSITION") || t.count("NORMAL");
    if (moves && !t.count("_POSITION4D") && t.count("POSITION"))
      fail(r, counts, "morph", at + ": no _POSITION4D delta");
    Vec3 xk = read3(P, i);
    if (t.count("POSITION")) xk = xk + read3(s.accessor(t.at("POSITION")), i);
    xk = (W * Vec4{xk.x, xk.y, xk.z, 1}).xyz();
    Vec4 pk = p4;
    if (t.count("_POSITION4D")) {
      const Vec4 d = read4(s.accessor(t.at("_POSITION4D")), i);
      const double tangent =
          (g == Geometry::euclidean ? std::abs(d.w) : std::abs(metric_dot(g, p4, d))) /
          (scale * std::max(1.0, max_abs(d)));
      r.max_invariant_error = std::max(r.max_invariant_error, tangent);
      if (tangent > 2e-6) fail(r, counts, "morph", at + ": delta not tangent");
      pk = p4 + d;
      const Point4 got = project_to_geometry(g, CF * pk);
      const double err = distance(g, got, exp_map(g, xk / R)) / (scale * scale);
      r.max_rule_error = std::max(r.max_rule_error, err);
      if (err > 4e-7)
        fail(r, counts, "morph",
             at + ": p4 + delta != port of the target by " + std::to_string(err));
    }
    if (t.count("_NORMAL4D") && p.attributes.count("NORMAL")) {
      Vec3 e = read3(s.accessor(p.attributes.at("NORMAL")), i);
      if (t.count("NORMAL")) e = e + read3(s.accessor(t.at("NORMAL")), i);
      if (length(e) < 1e-6) continue;
      e = normalize((W_normal * Vec4{e.x, e.y, e.z, 0}).xyz());
      const Vec4 n = read4(s.accessor(p.attributes.at("_NORMAL4D")), i) +
                     read4(s.accessor(t.at("_NORMAL4D")), i);
      const Point4 q = project_to_geometry(g, CF * pk);
      const Tangent4 have = normalized(g, project_to_tangent(g, q, CF * n));
      const Vec4 expect = surface_normal(g, xk / R, e).v;
      const double err = max_abs(have.v - expect) / std::max(1.0, max_abs(expect));
      if (err > 4e-5)
        fail(r, counts, "morph",
             at + ": normal is not the mapped target normal by " + std::to_string(err));
    }
  }
}

// Curved skins (docs/format.md, section 8.1): every B_j an isometry; where the fallback's rest
// pose is its bind pose (W_j IBM_j = W_N), C_j B_j = C_N (the bind pose is the static port);
// Euclidean: B_j = IBM_j (glTF skinning).
void check_skins(CheckResult& r, std::map<std::string, int>& counts, const Scene& s, Geometry g,
                 double R, const std::vector<Mat4>& curved, const std::vector<Mat4>& euclid) {
  const auto& doc = s.document;
  auto error = [](const Mat4& a, const Mat4& b) {
    double big = 1, err = 0;
    for (int k = 0; k < 16; ++k)
      big = std::max(big, std::abs(b.m[k])), err = std::max(err, std::abs(a.m[k] - b.m[k]));
    return err / big;
  };
  auto close = [&](const Mat4& a, const Mat4& b, double rel) { return error(a, b) <= rel; };
  for (std::size_t ni = 0; ni < doc.nodes.size(); ++ni) {
    const int si = doc.nodes[ni].skin;
    if (si < 0 || doc.nodes[ni].mesh < 0) continue;
    const tinygltf::Skin& skin = doc.skins[si];
    const std::string where = "skins[" + std::to_string(si) + "]";
    std::optional<std::vector<Mat4>> B;
    try {
      B = curved_space::skin_inverse_bind_matrices(skin, where);
    } catch (const Error& e) {
      fail(r, counts, "skin", e.what());
      continue;
    }
    if (!B) {
      fail(r, counts, "skin", where + " has no curved inverse bind matrices");
      continue;
    }
    bool rest_is_bind = true;
    std::vector<Mat4> ibm(skin.joints.size(), Mat4::identity());
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      if (skin.inverseBindMatrices >= 0)
        for (int k = 0; k < 16; ++k) ibm[j].m[k] = s.accessor(skin.inverseBindMatrices).get(j, k);
      // The inverse bind matrices are float: the rest pose is the bind pose to float precision.
      rest_is_bind &= close(euclid[skin.joints[j]] * ibm[j], euclid[ni], 1e-5);
    }
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      const Mat4& b = (*B)[j];
      double big = 1;
      for (double v : b.m) big = std::max(big, std::abs(v));
      if (check_isometry(g, Isometry{b}) > 1e-9 * big * big)
        fail(r, counts, "skin", where + " B_" + std::to_string(j) + " is not an isometry");
      if (rest_is_bind && !close(curved[skin.joints[j]] * b, curved[ni], 1e-5))
        fail(r, counts, "skin",
             where + " joint " + std::to_string(j) + ": C_j B_j != C_N in the bind pose by " +
                 std::to_string(error(curved[skin.joints[j]] * b, curved[ni])));
      Mat4 ibm_curved = ibm[j];  // in curved units: translation / R
      for (int row = 0; row < 3; ++row) ibm_curved(row, 3) /= R;
      if (g == Geometry::euclidean && !close(b, ibm_curved, 1e-5))
        fail(r, counts, "skin", where + " B_" + std::to_string(j) + " != the fallback's IBM");
    }
  }
}

}  // namespace

double drawn_deviation(Geometry g, double radius, const Vec3& a, const Vec3& b, const Vec3& c,
                       const Point4& pa, const Point4& pb, const Point4& pc) {
  if (g == Geometry::euclidean) return 0;
  const Vec3 x[3] = {a, b, c};
  const Point4 p[3] = {pa, pb, pc};
  double d = 0;
  for (int e = 0; e < 3; ++e) {
    const Point4 mid = exp_map(g, (x[e] + x[(e + 1) % 3]) * (0.5 / radius));
    d = std::max(d, point_segment_distance(g, mid, p[e], p[(e + 1) % 3]));
  }
  const Vec4 plane = plane_through(g, pa, pb, pc);
  if (!(plane == Vec4{})) {
    const Point4 centroid = exp_map(g, (a + b + c) * (1.0 / (3 * radius)));
    d = std::max(d, std::abs(point_plane_distance(g, centroid, plane)));
  }
  return d * radius;
}

std::size_t boundary_edges(const Scene& s, int mesh) {
  std::map<std::tuple<float, float, float>, int> ids;
  std::map<std::pair<int, int>, int> uses;
  for (const auto& p : s.document.meshes[mesh].primitives) {
    if (!(p.mode == 4 || p.mode == -1)) continue;
    const AccessorData& pos = s.accessor(p.attributes.at("POSITION"));
    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
      idx = s.accessor(p.indices).to_indices();
    } else {
      idx.resize(pos.count);
      for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
    }
    auto id = [&](std::uint32_t v) {
      const auto key = std::make_tuple(float(pos.get(v, 0)) + 0.f, float(pos.get(v, 1)) + 0.f,
                                       float(pos.get(v, 2)) + 0.f);
      return ids.emplace(key, int(ids.size())).first->second;
    };
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const int v[3] = {id(idx[t]), id(idx[t + 1]), id(idx[t + 2])};
      for (int e = 0; e < 3; ++e) {
        int a = v[e], b = v[(e + 1) % 3];
        if (a == b) continue;
        if (a > b) std::swap(a, b);
        ++uses[{a, b}];
      }
    }
  }
  std::size_t n = 0;
  for (const auto& [edge, count] : uses) n += count == 1;
  return n;
}

namespace {

// What check_converted's steps share.
struct Checking {
  const Scene& s;
  CheckResult& r;
  std::map<std::string, int>& counts;
  Geometry g = Geometry::euclidean;
  double R = 1;
  bool world = false;
  void fail(const std::string& kind, const std::string& what) const {
    test::fail(r, counts, kind, what);
  }
};

// Node matrices: isometries; object placement: T(exp(t/R)) Rot(r) of the fallback TRS. Returns
// the curved and Euclidean world matrices (an oracle of its own: no library node walk).
std::pair<std::vector<Mat4>, std::vector<Mat4>> check_nodes(const Checking& k) {
  const auto& doc = k.s.document;
  const Geometry g = k.g;
  const double R = k.R;
  const bool world = k.world;
  const std::size_t n = doc.nodes.size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (int c : doc.nodes[i].children) parent[c] = int(i);
  std::vector<Mat4> curved(n, Mat4::identity()), euclid(n, Mat4::identity());
  std::vector<char> done(n, 0);
  auto resolve = [&](auto&& self, std::size_t i) -> void {
    if (done[i]) return;
    const tinygltf::Node& node = doc.nodes[i];
    Mat4 local_c = Mat4::identity();
    const auto ext = node.extensions.find(kExt);
    if (ext == node.extensions.end() || !matrix_of(ext->second.Get("matrix"))) {
      k.fail("node", "nodes[" + std::to_string(i) + "] has no curved matrix");
    } else {
      local_c = *matrix_of(ext->second.Get("matrix"));
      double big = 1;
      for (double v : local_c.m) big = std::max(big, std::abs(v));
      if (check_isometry(g, Isometry{local_c}) > 1e-9 * big * big)
        k.fail("node", "nodes[" + std::to_string(i) + "] matrix is not an isometry");
    }
    if (node.matrix.size() == 16 ||
        (node.scale.size() == 3 &&
         !(node.scale[0] == 1 && node.scale[1] == 1 && node.scale[2] == 1)))
      k.fail("node", "nodes[" + std::to_string(i) + "] still has scale or a matrix");
    if (!world) {
      Vec3 t;
      Quat q;
      if (node.translation.size() == 3)
        t = {node.translation[0], node.translation[1], node.translation[2]};
      if (node.rotation.size() == 4)
        q = {node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]};
      const Mat4 expect = (translation(g, exp_map(g, t / R)) * rotation(q)).m;
      double err = 0, big = 1;
      for (int k = 0; k < 16; ++k)
        err = std::max(err, std::abs(expect.m[k] - local_c.m[k])),
        big = std::max(big, std::abs(expect.m[k]));
      if (err > 1e-12 * big)
        k.fail("node", "nodes[" + std::to_string(i) + "] matrix is not T(exp(t/R)) Rot(r)");
    }
    const Mat4 local_e = local_matrix(node);
    if (parent[i] >= 0) {
      self(self, std::size_t(parent[i]));
      curved[i] = curved[parent[i]] * local_c;
      euclid[i] = euclid[parent[i]] * local_e;
    } else {
      curved[i] = local_c;
      euclid[i] = local_e;
    }
    done[i] = 1;
  };
  for (std::size_t i = 0; i < n; ++i) resolve(resolve, i);

  return {curved, euclid};
}

// The stored points, normals and tangents of one primitive, vertex by vertex; returns the drawn
// points and their ideal Euclidean positions.
std::pair<std::vector<Point4>, std::vector<Vec3>> check_vertices(
    const Checking& k, const tinygltf::Primitive& p, const std::string& where, const Mat4& W,
    const Mat4& W_normal, const Mat4& CF) {
  const Scene& s = k.s;
  CheckResult& r = k.r;
  std::map<std::string, int>& counts = k.counts;
  const Geometry g = k.g;
  const double L = curvature_sign(g);
  const double R = k.R;
  const bool world = k.world;
  const AccessorData& P = s.accessor(p.attributes.at("POSITION"));
  const AccessorData& P4 = s.accessor(p.attributes.at("_POSITION4D"));
  const AccessorData* N =
      p.attributes.count("NORMAL") ? &s.accessor(p.attributes.at("NORMAL")) : nullptr;
  const AccessorData* N4 =
      p.attributes.count("_NORMAL4D") ? &s.accessor(p.attributes.at("_NORMAL4D")) : nullptr;
  const AccessorData* T =
      p.attributes.count("TANGENT") ? &s.accessor(p.attributes.at("TANGENT")) : nullptr;
  const AccessorData* T4 =
      p.attributes.count("_TANGENT4D") ? &s.accessor(p.attributes.at("_TANGENT4D")) : nullptr;
  std::vector<Point4> drawn(P.count);
  std::vector<Vec3> ideal_x(P.count);
  for (std::size_t i = 0; i < P.count; ++i) {
    const Vec4 p4 = read4(P4, i);
    ++r.vertices;
    const double scale = std::max(1.0, max_abs(p4));
    // Invariants of the stored values.
    const double pp = metric_dot(g, p4, p4);
    double inv = std::abs(pp - (g == Geometry::euclidean ? 0.0 : L)) / (scale * scale);
    if (g == Geometry::euclidean) inv = std::abs(p4.w - 1);
    if (g == Geometry::hyperbolic && !(p4.w > 0)) inv = 1;
    r.max_invariant_error = std::max(r.max_invariant_error, inv);
    if (inv > 2e-6)
      fail(r, counts, "invariant", where + " vertex " + std::to_string(i) + " <p,p> != L");
    // The placement rule.
    const Vec3 x = (Mat4(W) * Vec4{P.get(i, 0), P.get(i, 1), P.get(i, 2), 1}).xyz();
    ideal_x[i] = x;
    const Point4 ideal = exp_map(g, x / R);
    const Point4 got = project_to_geometry(g, CF * p4);
    drawn[i] = got;
    // float32 moves a stored point by about 6e-8 |p4|^2 (see port.cpp).
    const double err = distance(g, got, ideal) / (scale * scale);
    r.max_rule_error = std::max(r.max_rule_error, err);
    if (err > 2e-7)
      fail(r, counts, "rule",
           where + " vertex " + std::to_string(i) + ": C F p4 != exp(W P / R) by " +
               std::to_string(err));
    check_morph_targets(r, counts, g, R, p, s, W, W_normal, CF, i, where);
    // Normals and tangents: unit, tangent at p, and the fallback's mapped by the
    // differential of the exponential map (kernel surface_normal / surface_tangent, which
    // the kernel tests check against finite differences).
    for (int kind = 0; kind < 2; ++kind) {
      const AccessorData* E = kind == 0 ? N : T;
      const AccessorData* E4 = kind == 0 ? N4 : T4;
      if (!E || !E4) continue;
      Vec3 e = read3(*E, i);
      if (length(e) < 1e-6) continue;
      e = normalize(((kind == 0 ? W_normal : W) * Vec4{e.x, e.y, e.z, 0}).xyz());
      if (world && kind == 0 && [&] {
            double det = 0;
            for (int j = 0; j < 3; ++j) det += W(0, j) * W_normal(0, j);
            return det < 0;
          }())
        e = -e;
      const Vec4 v = read4(*E4, i);
      const double vv = metric_dot(g, v, v);
      const double pv = g == Geometry::euclidean ? v.w : metric_dot(g, p4, v);
      const double s2 = scale * std::max(1.0, max_abs(v));
      const double ierr = std::max(std::abs(vv - 1), std::abs(pv)) / s2;
      r.max_invariant_error = std::max(r.max_invariant_error, ierr);
      if (ierr > 2e-5)
        fail(r, counts, "invariant",
             where + (kind ? " tangent " : " normal ") + std::to_string(i) +
                 " not unit or not tangent");
      const Vec4 expect =
          kind == 0 ? surface_normal(g, x / R, e).v : surface_tangent(g, x / R, e).v;
      const Vec4 have = CF * v;
      const double terr = max_abs(have - expect) / std::max(1.0, max_abs(expect));
      if (terr > 2e-5)
        fail(r, counts, "normal rule",
             where + (kind ? " tangent " : " normal ") + std::to_string(i) +
                 " is not the mapped fallback by " + std::to_string(terr));
    }
  }
  return {drawn, ideal_x};
}

// Triangles and lines: the tolerance.
void check_tolerance(const Checking& k, const tinygltf::Primitive& p, const std::string& where,
                     double tolerance, const std::vector<Point4>& drawn,
                     const std::vector<Vec3>& ideal_x) {
  const Scene& s = k.s;
  CheckResult& r = k.r;
  std::map<std::string, int>& counts = k.counts;
  const Geometry g = k.g;
  const double R = k.R;
  const AccessorData& P = s.accessor(p.attributes.at("POSITION"));
  const AccessorData& P4 = s.accessor(p.attributes.at("_POSITION4D"));
  std::vector<std::uint32_t> idx;
  if (p.indices >= 0) {
    idx = s.accessor(p.indices).to_indices();
  } else {
    idx.resize(P.count);
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
  }
  const int mode = p.mode < 0 ? 4 : p.mode;
  if (mode == 4) r.triangles += idx.size() / 3;
  if (tolerance <= 0 || g == Geometry::euclidean) return;
  auto slack = [&](std::initializer_list<std::uint32_t> vs) {
    double big = 1;
    for (auto v : vs) big = std::max(big, max_abs(read4(P4, v)));
    return 4e-7 * R * big * big;
  };
  if (mode == 4) {
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const std::uint32_t a = idx[t], b = idx[t + 1], c = idx[t + 2];
      const double d =
          drawn_deviation(g, R, ideal_x[a], ideal_x[b], ideal_x[c], drawn[a], drawn[b], drawn[c]);
      r.max_deviation = std::max(r.max_deviation, d);
      if (d > tolerance * (1 + 1e-6) + slack({a, b, c}))
        fail(r, counts, "tolerance",
             where + " triangle " + std::to_string(t / 3) + " deviates " + std::to_string(d) +
                 " > " + std::to_string(tolerance));
    }
  } else if (mode == 1 || mode == 2 || mode == 3) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> segs;
    if (mode == 1)
      for (std::size_t i = 0; i + 1 < idx.size(); i += 2) segs.push_back({idx[i], idx[i + 1]});
    else
      for (std::size_t i = 0; i + 1 < idx.size(); ++i) segs.push_back({idx[i], idx[i + 1]});
    if (mode == 2 && idx.size() > 2) segs.push_back({idx.back(), idx.front()});
    for (const auto& [a, b] : segs) {
      const Point4 mid = exp_map(g, (ideal_x[a] + ideal_x[b]) * (0.5 / R));
      const double d = point_segment_distance(g, mid, drawn[a], drawn[b]) * R;
      r.max_deviation = std::max(r.max_deviation, d);
      if (d > tolerance * (1 + 1e-6) + slack({a, b}))
        fail(r, counts, "tolerance", where + " segment deviates " + std::to_string(d));
    }
  }
}

}  // namespace

CheckResult check_converted(const Scene& s, double tolerance) {
  CheckResult r;
  std::map<std::string, int> counts;
  const auto& doc = s.document;
  const auto root = doc.extensions.find(kExt);
  if (root == doc.extensions.end()) {
    r.failures.push_back("no root extension");
    return r;
  }
  if (std::find(doc.extensionsUsed.begin(), doc.extensionsUsed.end(), kExt) ==
      doc.extensionsUsed.end())
    r.failures.push_back("not in extensionsUsed");
  if (std::find(doc.extensionsRequired.begin(), doc.extensionsRequired.end(), kExt) !=
      doc.extensionsRequired.end())
    r.failures.push_back("in extensionsRequired");
  const auto geometry = parse_geometry(root->second.Get("geometry").Get<std::string>());
  if (!geometry) {
    r.failures.push_back("bad geometry");
    return r;
  }
  const Geometry g = *geometry;
  const double R = root->second.Get("radius").GetNumberAsDouble();
  const bool world = root->second.Get("placement").Get<std::string>() == "world";
  if (root->second.Get("mapping").Get<std::string>() != "exponential")
    r.failures.push_back("mapping is not exponential");

  const Checking k{s, r, counts, g, R, world};
  const auto [curved, euclid] = check_nodes(k);

  std::vector<char> mesh_checked(doc.meshes.size(), 0);
  for (std::size_t ni = 0; ni < doc.nodes.size(); ++ni) {
    const int mi = doc.nodes[ni].mesh;
    if (mi < 0) continue;
    const Mat4 C = world ? curved[ni] : Mat4::identity();
    const Mat4 W = world ? euclid[ni] : Mat4::identity();
    // Object placement: the rule is local, so one node per mesh is enough.
    if (!world && mesh_checked[mi]) continue;
    mesh_checked[mi] = 1;
    Mat4 W_normal = Mat4::identity();  // inverse transpose of W's 3x3, up to scale
    {
      // cofactor of the 3x3 block
      auto m = [&](int a, int b) { return W(a, b); };
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
          W_normal(i, j) = m(i1, j1) * m(i2, j2) - m(i1, j2) * m(i2, j1);
        }
    }
    const auto& prims = doc.meshes[mi].primitives;
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      const auto& p = prims[pi];
      const std::string where =
          "meshes[" + std::to_string(mi) + "].primitives[" + std::to_string(pi) + "]";
      if (!p.attributes.count("POSITION")) continue;
      if (!p.attributes.count("_POSITION4D")) {
        fail(r, counts, "attribute", where + " has no _POSITION4D");
        continue;
      }
      const AccessorData& P = s.accessor(p.attributes.at("POSITION"));
      const AccessorData& P4 = s.accessor(p.attributes.at("_POSITION4D"));
      if (P4.type != TINYGLTF_TYPE_VEC4 || P4.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT ||
          P4.count != P.count) {
        fail(r, counts, "attribute", where + " _POSITION4D is not VEC4 float of POSITION's count");
        continue;
      }
      if (p.attributes.count("NORMAL") != p.attributes.count("_NORMAL4D"))
        fail(r, counts, "attribute", where + " NORMAL and _NORMAL4D differ");
      if (p.attributes.count("TANGENT") != p.attributes.count("_TANGENT4D"))
        fail(r, counts, "attribute", where + " TANGENT and _TANGENT4D differ");
      Mat4 F = Mat4::identity();
      if (auto e = p.extensions.find(kExt); e != p.extensions.end()) {
        const auto m = matrix_of(e->second.Get("frame"));
        if (!m)
          fail(r, counts, "frame", where + " frame is not 16 numbers");
        else
          F = *m;
        double big = 1;
        for (double v : F.m) big = std::max(big, std::abs(v));
        if (check_isometry(g, Isometry{F}) > 1e-9 * big * big)
          fail(r, counts, "frame", where + " frame is not an isometry");
      }
      const Mat4 CF = C * F;
      const auto [drawn, ideal_x] = check_vertices(k, p, where, W, W_normal, CF);
      check_tolerance(k, p, where, tolerance, drawn, ideal_x);
    }
  }
  check_skins(r, counts, s, g, R, curved, euclid);
  return r;
}

}  // namespace curvify::test
