// The prepare phase of a unit (unit_converter.h): the unit's Euclidean transform baked into its
// vertex data, directions repaired, strips and fans as lists, and the triangles that refine
// gathered. It changes the scene, so convert_meshes runs it for one unit at a time.
#include <cmath>
#include <cstring>

#include "curvify/curved_space.h"
#include "curvify/parallel.h"
#include "unit_converter.h"

namespace curvify::convert_detail {

namespace {

// The first element of an index accessor that is not below vertex_count (-1 when none), read
// in place (indices_of copies).
std::ptrdiff_t first_out_of_range(const AccessorData& d, std::size_t vertex_count,
                                  unsigned threads) {
  auto scan = [&](auto type) -> std::ptrdiff_t {
    using T = decltype(type);
    const unsigned char* bytes = d.bytes.data();
    return parallel_reduce(
        threads, d.count, std::size_t(1) << 16, std::ptrdiff_t(-1),
        [&](std::ptrdiff_t& found, std::size_t i) {
          T v;
          std::memcpy(&v, bytes + i * sizeof(T), sizeof(T));
          if (found < 0 && std::size_t(v) >= vertex_count) found = std::ptrdiff_t(i);
        },
        [](std::ptrdiff_t& a, std::ptrdiff_t b) {
          if (a < 0) a = b;
        });
  };
  if (d.type == TINYGLTF_TYPE_SCALAR) switch (d.component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return scan(std::uint32_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return scan(std::uint16_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return scan(std::uint8_t{});
    }
  const std::vector<std::uint32_t> idx = d.to_indices();
  for (std::size_t i = 0; i < idx.size(); ++i)
    if (idx[i] >= vertex_count) return std::ptrdiff_t(i);
  return -1;
}

// Triangle strips and fans as lists (readers already do this; scenes built in memory may not),
// in the spec's order (curvify::triangle_list, as the glTF reader).
void to_triangle_list(Converter& c, tinygltf::Primitive& p, std::size_t vertex_count,
                      const std::string& where) {
  const int mode = mode_of(p);
  if (mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) return;
  const std::vector<std::uint32_t> in = indices_of(c, p, vertex_count, where);
  const std::vector<std::uint32_t> out = triangle_list(mode, in);
  p.indices = c.replace_accessor(p.indices, AccessorData::from_indices(out));
  p.mode = TINYGLTF_MODE_TRIANGLES;
}

}  // namespace

int UnitConverter::bake(int acc, Role role, int base, const std::string& where) {
  if (identity_ || acc < 0) return acc;
  const auto key = std::make_tuple(acc, role, base);
  if (auto it = baked_.find(key); it != baked_.end()) return it->second;
  const AccessorData& in = c_.scene.accessor(acc);
  const int n = in.components();
  if ((role == Role::tangent && n != 4) || (role != Role::tangent && n != 3))
    c_.fail(where + ": accessor " + std::to_string(acc) + " has " + std::to_string(n) +
            " components, not " + (role == Role::tangent ? "4" : "3"));
  const AccessorData* base_data = base >= 0 ? &c_.scene.accessor(base) : nullptr;
  if (base_data && base_data->count != in.count)
    c_.fail(where + ": a morph target has " + std::to_string(in.count) + " values for " +
            std::to_string(base_data->count) + " vertices");
  const Mat3& lin = u_.bake.a;
  std::vector<float> out(in.count * std::size_t(n));
  for (std::size_t i = 0; i < in.count; ++i) {
    Vec3 v = read_vec3(in, i), r;
    switch (role) {
      case Role::position:
        r = u_.bake.apply(v);
        break;
      case Role::position_delta:
        r = lin * v;
        break;
      case Role::normal:
      case Role::tangent: {
        const Mat3& m = role == Role::normal ? normal_map_ : lin;
        r = normalize(m * v);
        if (r == Vec3{}) r = v;
        break;
      }
      case Role::normal_delta:
      case Role::tangent_delta: {
        // The baked base is m b / |m b|; the delta m v / |m b| keeps every blend b + sum w v
        // pointing where m (b + sum w v) points, for any weights, and stays linear (so
        // refinement interpolates it like the base). Renderers normalize the blend.
        const Mat3& m = role == Role::normal_delta ? normal_map_ : lin;
        Vec3 b{};
        if (base_data) b = read_vec3(*base_data, i);
        const double base_length = length(m * b);
        r = base_length > 0 ? (m * v) / base_length : m * v;
        break;
      }
    }
    out[i * n] = float(r.x), out[i * n + 1] = float(r.y), out[i * n + 2] = float(r.z);
    if (n == 4) out[i * n + 3] = float(flip_ ? -in.get(i, 3) : in.get(i, 3));
  }
  const int type = n == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3;
  const std::string name = c_.doc.accessors[acc].name;
  const int result = c_.replace_accessor(acc, AccessorData::from_floats(type, out), name);
  baked_.emplace(key, result);
  return result;
}

// Normals and tangents must be unit vectors (glTF 3.7.2.1); some sources hold zero normals
// ("vn 0 0 0") or unnormalized ones. Zero ones take the area-weighted normal of their faces,
// the rest are normalized; tangents are normalized and their handedness made +-1.
void UnitConverter::repair_directions(tinygltf::Primitive& p, const std::string& where) {
  for (const char* name : {"NORMAL", "TANGENT"}) {
    const auto it = p.attributes.find(name);
    if (it == p.attributes.end()) continue;
    const AccessorData& in = c_.scene.accessor(it->second);
    const int n = in.components();
    if (n != (std::string(name) == "NORMAL" ? 3 : 4)) continue;
    std::vector<std::size_t> zero;
    bool change = false;
    for (std::size_t i = 0; i < in.count; ++i) {
      const Vec3 v = read_vec3(in, i);
      const double l2 = dot(v, v);
      if (!(l2 > 1e-24) || !std::isfinite(l2))
        zero.push_back(i), change = true;
      else if (std::abs(l2 - 1) > 1e-6)
        change = true;
      if (n == 4 && std::abs(in.get(i, 3)) != 1) change = true;
    }
    if (!change) continue;
    std::vector<Vec3> fix(in.count);
    if (!zero.empty()) {
      // Area-weighted face normals (triangles), or +y for lines and points.
      const int mode = mode_of(p);
      const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        const std::vector<std::uint32_t> idx = indices_of(c_, p, pos.count, where);
        for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
          Vec3 q[3];
          for (int k = 0; k < 3; ++k) q[k] = read_vec3(pos, idx[t + k]);
          Vec3 face = cross(q[1] - q[0], q[2] - q[0]);
          if (flip_) face = -face;  // the winding is reversed later
          if (std::string(name) == "TANGENT") face = normalize(q[1] - q[0]) * length(face);
          for (int k = 0; k < 3; ++k) fix[idx[t + k]] = fix[idx[t + k]] + face;
        }
      }
    }
    std::vector<float> out(in.count * std::size_t(n));
    for (std::size_t i = 0; i < in.count; ++i) {
      Vec3 v = normalize(read_vec3(in, i));
      if (!(dot(v, v) > 0.5) || !std::isfinite(v.x + v.y + v.z)) {
        v = normalize(fix[i]);
        if (!(dot(v, v) > 0.5)) v = {0, 1, 0};
      }
      out[i * n] = float(v.x), out[i * n + 1] = float(v.y), out[i * n + 2] = float(v.z);
      if (n == 4) out[i * n + 3] = in.get(i, 3) < 0 ? -1.f : 1.f;
    }
    if (!zero.empty())
      warn(where + ": " + std::to_string(zero.size()) + " zero-length " + name +
           " vectors replaced (by face normals where faces use them)");
    const std::string acc_name = c_.doc.accessors[it->second].name;
    it->second = c_.replace_accessor(
        it->second,
        AccessorData::from_floats(n == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, out), acc_name);
  }
}

void UnitConverter::prepare_primitives() {
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  active_.assign(mesh.primitives.size(), 0);
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    tinygltf::Primitive& p = mesh.primitives[pi];
    const std::string where = prim_name(u_.mesh, pi);
    const auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) {
      warn(where + ": no POSITION; left without curved-space data");
      continue;
    }
    for (const std::string_view name : curved_space::kAttributes)
      if (p.attributes.count(std::string(name)))
        c_.fail(where + ": already has " + std::string(name) + " (converted twice?)");
    const AccessorData& pd = c_.scene.accessor(pos->second);
    if (pd.components() != 3) c_.fail(where + ": POSITION is not VEC3");
    if (const std::ptrdiff_t i = first_non_finite(pd, c_.options.threads); i >= 0)
      c_.fail(where + ": POSITION " + std::to_string(i) + " is not finite");
    active_[pi] = 1;
    to_triangle_list(c_, p, pd.count, where);
    const auto original = p.attributes;
    for (auto& [name, acc] : p.attributes) {
      if (name == "POSITION") acc = bake(acc, Role::position, -1, where);
      if (name == "NORMAL") acc = bake(acc, Role::normal, -1, where);
      if (name == "TANGENT") acc = bake(acc, Role::tangent, -1, where);
    }
    auto base = [&](const char* name) {
      const auto it = original.find(name);
      return it == original.end() ? -1 : it->second;
    };
    for (auto& target : p.targets)
      for (auto& [name, acc] : target) {
        if (name == "POSITION") acc = bake(acc, Role::position_delta, -1, where);
        if (name == "NORMAL") acc = bake(acc, Role::normal_delta, base("NORMAL"), where);
        if (name == "TANGENT") acc = bake(acc, Role::tangent_delta, base("TANGENT"), where);
      }
    repair_directions(p, where);
  }
}

void UnitConverter::prepare() {
  holding_ = true;
  try {
    prepare_primitives();
    gather_triangles();
  } catch (...) {
    error_ = std::current_exception();
  }
}

void UnitConverter::gather_triangles() {
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    tinygltf::Primitive& p = mesh.primitives[pi];
    if (!active_[pi] || mode_of(p) != TINYGLTF_MODE_TRIANGLES) continue;
    const std::string where = prim_name(u_.mesh, pi);
    const std::size_t count = vertex_count(p);
    const bool refine =
        c_.refine != Refine::none && (c_.g != Geometry::euclidean || std::isfinite(c_.max_edge));
    if (!refine && !flip_) {
      // Indices kept as they are: checked in place.
      const std::size_t n = p.indices >= 0 ? c_.scene.accessor(p.indices).count : count;
      if (p.indices >= 0) {
        const AccessorData& d = c_.scene.accessor(p.indices);
        if (const std::ptrdiff_t i = first_out_of_range(d, count, c_.options.threads); i >= 0)
          c_.fail(where + ": index " + std::to_string(std::uint64_t(d.get(std::size_t(i), 0))) +
                  " is out of range (" + std::to_string(count) + " vertices)");
      }
      if (n % 3 != 0) c_.fail(where + ": " + std::to_string(n) + " indices, not a multiple of 3");
      triangles_in_ += n / 3;
      continue;
    }
    std::vector<std::uint32_t> idx = indices_of(c_, p, count, where);
    if (idx.size() % 3 != 0)
      c_.fail(where + ": " + std::to_string(idx.size()) + " indices, not a multiple of 3");
    if (flip_)
      for (std::size_t t = 0; t < idx.size(); t += 3) std::swap(idx[t + 1], idx[t + 2]);
    triangles_in_ += idx.size() / 3;
    if (!refine) {
      if (flip_) p.indices = c_.replace_accessor(p.indices, AccessorData::from_indices(idx));
      continue;
    }
    Input in;
    in.prim = pi;
    UsedVertices used = used_vertices(idx, count);
    in.kept = std::move(used.kept), in.indices = std::move(used.local);
    const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
    in.positions.reserve(in.kept.size());
    for (const std::uint32_t v : in.kept) in.positions.push_back(canonical_zero(read_vec3(pos, v)));
    inputs_.push_back(std::move(in));
  }
}

}  // namespace curvify::convert_detail
