// Morph targets in curved space (docs/format.md, section 4.1): each target of a ported primitive
// gets 4D deltas beside its Euclidean ones. The target point pk is the port of POSITION +
// POSITION_k by the placement rule, in the primitive's frame, and its delta at the base point p0
// is pk / (L <p0, pk>) - p0 (curved_space::morph_position_delta): tangent at p0 and exact at
// the target. Normal and tangent deltas are the differences of the ported directions.
#include <cmath>
#include <optional>
#include <string>

#include "curvify/curved_space.h"
#include "port.h"

namespace curvify::convert_detail {

namespace {

int find(const std::map<std::string, int>& attributes, const char* name) {
  const auto it = attributes.find(name);
  return it == attributes.end() ? -1 : it->second;
}

// The ported points (and directions, when `dirs` is given) of positions x (source units), in
// the frame: frame_inverse * port, in double.
struct Ported4 {
  std::vector<Vec4> points, vectors;
};

Ported4 port_all(const Converter& c, const std::vector<Vec3>& x, const std::vector<Vec3>* dirs,
                 bool tangents, const Isometry& frame_inverse) {
  std::vector<Vec3> curved(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) curved[i] = x[i] / c.radius;
  Ported4 out;
  out.points.resize(x.size());
  if (dirs) {
    out.vectors.resize(x.size());
    if (tangents)
      port_points_and_tangents(c.g, curved, *dirs, out.points, out.vectors);
    else
      port_points_and_normals(c.g, curved, *dirs, out.points, out.vectors);
    for (Vec4& v : out.vectors) v = frame_inverse.m * v;
  } else {
    port_points(c.g, curved, out.points);
  }
  for (Vec4& p : out.points) p = frame_inverse.m * p;
  return out;
}

std::vector<Vec3> vec3s(const AccessorData& d) {
  std::vector<Vec3> v(d.count);
  for (std::size_t i = 0; i < d.count; ++i) v[i] = read_vec3(d, i);
  return v;
}

}  // namespace

void port_morph_targets(Converter& c, const MeshUnit& u, int prim) {
  tinygltf::Primitive& p = c.doc.meshes[u.mesh].primitives[prim];
  if (p.targets.empty() || !p.attributes.count(curved_space::kPosition4D)) return;
  const std::string where =
      "meshes[" + std::to_string(u.mesh) + "].primitives[" + std::to_string(prim) + "]";
  Isometry frame_inverse;
  if (const std::optional<Mat4> f = curved_space::primitive_frame(p))
    frame_inverse = inverse(c.g, Isometry{*f});
  const std::vector<Vec3> base = vec3s(c.scene.accessor(p.attributes.at("POSITION")));
  const std::size_t n = base.size();
  const bool has_normal =
      p.attributes.count(curved_space::kNormal4D) && p.attributes.count("NORMAL");
  const bool has_tangent =
      p.attributes.count(curved_space::kTangent4D) && p.attributes.count("TANGENT");
  const std::vector<Vec3> normals =
      has_normal ? vec3s(c.scene.accessor(p.attributes.at("NORMAL"))) : std::vector<Vec3>{};
  const std::vector<Vec3> tangents =
      has_tangent ? vec3s(c.scene.accessor(p.attributes.at("TANGENT"))) : std::vector<Vec3>{};
  const Ported4 p0 = port_all(c, base, nullptr, false, frame_inverse);
  const Ported4 n0 = has_normal ? port_all(c, base, &normals, false, frame_inverse) : Ported4{};
  const Ported4 t0 = has_tangent ? port_all(c, base, &tangents, true, frame_inverse) : Ported4{};
  for (std::size_t k = 0; k < p.targets.size(); ++k) {
    auto& target = p.targets[k];
    const int dp = find(target, "POSITION"), dn = find(target, "NORMAL"),
              dt = find(target, "TANGENT");
    if (dp < 0 && dn < 0 && dt < 0) continue;
    const std::string at = where + ": morph target " + std::to_string(k);
    auto moved = [&](int acc, const std::vector<Vec3>& from) {
      std::vector<Vec3> v = from;
      if (acc < 0) return v;
      const AccessorData& d = c.scene.accessor(acc);
      if (d.count != n || d.components() != 3)
        c.fail(at + ": accessors[" + std::to_string(acc) + "] does not match POSITION");
      for (std::size_t i = 0; i < n; ++i) v[i] = v[i] + read_vec3(d, i);
      return v;
    };
    const std::vector<Vec3> xk = moved(dp, base);
    auto store = [&](const char* name, const std::vector<Vec4>& deltas) {
      AccessorData out = float_accessor(TINYGLTF_TYPE_VEC4, n);
      float* f = float_data(out);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec4& d = deltas[i];
        f[i * 4] = float(d.x), f[i * 4 + 1] = float(d.y), f[i * 4 + 2] = float(d.z),
              f[i * 4 + 3] = float(d.w);
        for (int j = 0; j < 4; ++j)
          if (!std::isfinite(f[i * 4 + j]))
            c.fail(at + ": " + name + " " + std::to_string(i) +
                   " is not finite in float (coordinates too large to port)");
      }
      target[name] = c.scene.add_accessor(std::move(out));
    };
    std::vector<Vec4> deltas(n);
    if (dp >= 0) {
      const Ported4 pk = port_all(c, xk, nullptr, false, frame_inverse);
      for (std::size_t i = 0; i < n; ++i) {
        const std::optional<Vec4> d =
            curved_space::morph_position_delta(c.g, p0.points[i], pk.points[i]);
        if (!d)
          c.fail(at + ": vertex " + std::to_string(i) +
                 " moves a quarter turn or more around the space; no 4D morph delta reaches it "
                 "(use a larger radius)");
        deltas[i] = *d;
      }
      store(curved_space::kPosition4D, deltas);
    }
    // Normals (kind 0) and tangents (kind 1): the ported target direction minus the base's.
    for (const int kind : {0, 1}) {
      if (!(kind == 0 ? has_normal : has_tangent)) continue;
      std::vector<Vec3> directions = moved(kind == 0 ? dn : dt, kind == 0 ? normals : tangents);
      for (Vec3& v : directions) v = normalize(v);
      const Ported4 ported = port_all(c, xk, &directions, kind == 1, frame_inverse);
      const Ported4& base_directions = kind == 0 ? n0 : t0;
      for (std::size_t i = 0; i < n; ++i)
        deltas[i] = ported.vectors[i] - base_directions.vectors[i];
      store(kind == 0 ? curved_space::kNormal4D : curved_space::kTangent4D, deltas);
    }
  }
}

}  // namespace curvify::convert_detail
