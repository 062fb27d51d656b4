// Meshes, one placed unit at a time: bake the unit's Euclidean transform into the vertex data
// (positions, normals by the cofactor matrix, tangents, morph deltas; winding reversed for a
// negative determinant), refine triangles and lines, then port every primitive (port.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <string>
#include <tuple>

#include "converter.h"
#include "curvify/curved_space.h"
#include "curvify/parallel.h"
#include "port.h"
#include "skin_poses.h"

namespace curvify::convert_detail {

namespace {

enum class Role { position, normal, tangent, position_delta, normal_delta, tangent_delta };

std::string prim_name(int mesh, std::size_t prim) {
  return "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(prim) + "]";
}

int mode_of(const tinygltf::Primitive& p) {
  return p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
}

// The primitive's vertex indices (an explicit list for non-indexed primitives).
std::vector<std::uint32_t> indices_of(const Converter& c, const tinygltf::Primitive& p,
                                      std::size_t vertex_count, const std::string& where) {
  std::vector<std::uint32_t> idx;
  if (p.indices >= 0) {
    idx = c.scene.accessor(p.indices).to_indices();
    for (const std::uint32_t i : idx)
      if (i >= vertex_count)
        c.fail(where + ": index " + std::to_string(i) + " is out of range (" +
               std::to_string(vertex_count) + " vertices)");
  } else {
    idx.resize(vertex_count);
    std::iota(idx.begin(), idx.end(), 0u);
  }
  return idx;
}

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

class UnitConverter {
 public:
  UnitConverter(Converter& c, const MeshUnit& u) : c_(c), u_(u) {
    const double det = u.bake.a.determinant();
    flip_ = det < 0;
    identity_ = u.bake.is_identity();
    normal_map_ = u.bake.a.cofactor();
    if (det < 0)
      for (auto& row : normal_map_.m)
        for (double& v : row) v = -v;
  }

  // The three phases of convert_meshes: prepare (bake, repair, gather what refines; changes the
  // scene), refine (refinement and attribute interpolation; reads the scene only, so units run
  // in parallel), finish (the results into the scene, lines, certification, porting). A phase
  // that fails keeps its error for finish, which throws it in unit order.
  void prepare();
  void refine(std::size_t max_triangles);
  void finish();
  std::size_t triangles_in() const { return triangles_in_; }

 private:
  // A triangle primitive to refine: its vertices that triangles use, and indices into them.
  struct Input {
    std::size_t prim;
    std::vector<std::uint32_t> kept, indices;
    std::vector<Vec3> positions;
  };
  void prepare_primitives();
  void gather_triangles();
  int bake(int acc, Role role, int base, const std::string& where);
  void repair_directions(tinygltf::Primitive& p, const std::string& where);
  void apply_refinement();
  void refine_morph_targets_of_unit();
  void refine_skinned_poses_of_unit();
  template <typename Posed>
  bool refine_pose(const std::string& pose, const Posed& posed, double& deviation);
  // The refiner's limits for this conversion, with `reserved` triangles counted elsewhere.
  RefineParams refine_params(std::size_t reserved) const {
    RefineParams params;
    params.geometry = c_.g;
    params.radius = c_.radius;
    params.tolerance = c_.tolerance;
    params.max_edge = c_.max_edge;
    params.max_triangles =
        c_.options.max_triangles > reserved ? c_.options.max_triangles - reserved : 0;
    return params;
  }
  void refine_lines_of(std::size_t prim);
  void certify(std::size_t prim);
  VertexData interpolate(std::size_t prim, std::span<const std::uint32_t> kept,
                         std::span<const VertexRecipe> recipes,
                         std::span<const Vec3> new_positions) const;
  void store(std::size_t prim, VertexData out, std::vector<std::uint32_t> indices);
  std::size_t vertex_count(const tinygltf::Primitive& p) const {
    return c_.scene.accessor(p.attributes.at("POSITION")).count;
  }

  Converter& c_;
  const MeshUnit& u_;
  bool flip_ = false, identity_ = true;
  Mat3 normal_map_;
  std::map<std::tuple<int, Role, int>, int> baked_;
  std::vector<char> active_;  // primitives with POSITION
  std::size_t triangles_in_ = 0;
  std::vector<Input> inputs_;
  RefineResult result_;
  std::vector<VertexData> interpolated_;  // per input with new vertices
  std::exception_ptr error_;
  // Warnings of prepare, given out by finish (in the order of a unit converted alone).
  bool holding_ = false;
  std::vector<std::string> held_;
  void warn(const std::string& what) {
    if (holding_)
      held_.push_back(what);
    else
      c_.warn(what);
  }
};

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

void UnitConverter::finish() {
  holding_ = false;
  for (const std::string& w : held_) c_.warn(w);
  held_.clear();
  if (error_) std::rethrow_exception(error_);
  apply_refinement();
  refine_morph_targets_of_unit();
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const int mode = mode_of(mesh.primitives[pi]);
    if (active_[pi] && (mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
                        mode == TINYGLTF_MODE_LINE_STRIP))
      refine_lines_of(pi);
  }
  if (c_.refine != Refine::none && c_.tolerance > 0)
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi)
      if (active_[pi]) certify(pi);
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi)
    if (active_[pi]) port_primitive(c_, u_, int(pi)), port_morph_targets(c_, u_, int(pi));
}

// The tolerance the file states is certified on what is written: every triangle and segment of
// the primitive, from its float32 POSITION and indices, by the measure curvify-inspect uses
// (triangle_deviation, segment_deviation). The refinement measured the same data, so this only
// fails where it could not split further (float32) or on a bug; either way the file would
// break its promise, so the conversion stops instead.
void UnitConverter::certify(std::size_t prim) {
  const tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  const int mode = mode_of(p);
  const bool triangles = mode == TINYGLTF_MODE_TRIANGLES;
  const bool lines = mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
                     mode == TINYGLTF_MODE_LINE_STRIP;
  if (!triangles && !lines) return;
  const std::string where = prim_name(u_.mesh, prim);
  const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
  const std::vector<std::uint32_t> idx = indices_of(c_, p, pos.count, where);
  const DeviationContext ctx(c_.g, c_.radius);
  const unsigned threads = c_.options.threads;
  constexpr std::size_t kPiece = 4096;
  std::vector<Point4> ported(pos.count);
  std::vector<Vec3> x(pos.count);
  parallel_ranges(threads, pos.count, kPiece, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) x[i] = read_vec3(pos, i), ported[i] = ctx.port(x[i]);
  });
  // The worst element, the first one of equal worst deviations (pieces combine in order).
  using Worst = std::pair<double, std::size_t>;
  auto keep_worse = [](Worst& w, const Worst& piece) {
    if (piece.first > w.first) w = piece;
  };
  Worst worst_found{0.0, 0};
  if (triangles) {
    worst_found = parallel_reduce(
        threads, idx.size() / 3, kPiece, Worst{0.0, 0},
        [&](Worst& w, std::size_t t) {
          const std::uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
          keep_worse(w, {ctx.triangle_s2(x[a], x[b], x[c], ported[a], ported[b], ported[c]), t});
        },
        keep_worse);
  }
  double worst = worst_found.first;
  std::size_t worst_element = worst_found.second;
  auto record = [&](double s2, std::size_t element) {
    if (s2 > worst) worst = s2, worst_element = element;
  };
  if (!triangles) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
    const std::size_t step = mode == TINYGLTF_MODE_LINE ? 2 : 1;
    for (std::size_t i = 0; i + 1 < idx.size(); i += step) segments.push_back({idx[i], idx[i + 1]});
    if (mode == TINYGLTF_MODE_LINE_LOOP && idx.size() > 2)
      segments.push_back({idx.back(), idx.front()});
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const auto [a, b] = segments[k];
      record(ctx.segment_s2(x[a], x[b], ported[a], ported[b]), k);
    }
  }
  const double deviation = ctx.distance_of(worst) * c_.radius;
  c_.max_deviation = std::max(c_.max_deviation.value_or(0.0), deviation);
  // The refinement decides on the same values in double; the margin covers only the rounding
  // of its comparisons (s2 against the tolerance's s2).
  if (deviation > c_.tolerance * (1 + 1e-9))
    c_.fail(where + ": " + (triangles ? "triangle " : "segment ") + std::to_string(worst_element) +
            " deviates " + std::to_string(deviation) +
            " from its ideal surface, more than the tolerance " + std::to_string(c_.tolerance) +
            " (source units): float32 positions cannot be split further there; raise the tolerance "
            "or the radius");
}

VertexData UnitConverter::interpolate(std::size_t prim, std::span<const std::uint32_t> kept,
                                      std::span<const VertexRecipe> recipes,
                                      std::span<const Vec3> new_positions) const {
  const tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  VertexSource in;
  for (const auto& [name, acc] : p.attributes)
    in.attributes.push_back({name, &c_.scene.accessor(acc)});
  for (const auto& target : p.targets) {
    auto& t = in.targets.emplace_back();
    for (const auto& [name, acc] : target) t.push_back({name, &c_.scene.accessor(acc)});
  }
  return interpolate_vertices(in, kept, recipes, new_positions,
                              threads_for(c_.options.threads, kept.size() + recipes.size()));
}

void UnitConverter::store(std::size_t prim, VertexData out, std::vector<std::uint32_t> indices) {
  tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  std::size_t k = 0;
  for (auto& [name, acc] : p.attributes) {
    const std::string acc_name = c_.doc.accessors[acc].name;
    acc = c_.replace_accessor(acc, std::move(out.attributes[k++].data), acc_name);
  }
  for (std::size_t t = 0; t < p.targets.size(); ++t) {
    k = 0;
    for (auto& [name, acc] : p.targets[t])
      acc = c_.replace_accessor(acc, std::move(out.targets[t][k++].data));
  }
  p.indices = c_.replace_accessor(p.indices, AccessorData::from_indices(indices));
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
    std::vector<std::uint32_t> remap(count, UINT32_MAX);
    for (const std::uint32_t i : idx) remap[i] = 0;
    for (std::uint32_t i = 0; i < count; ++i)
      if (remap[i] == 0) remap[i] = std::uint32_t(in.kept.size()), in.kept.push_back(i);
    in.indices.resize(idx.size());
    for (std::size_t i = 0; i < idx.size(); ++i) in.indices[i] = remap[idx[i]];
    const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
    in.positions.reserve(in.kept.size());
    for (const std::uint32_t v : in.kept) in.positions.push_back(canonical_zero(read_vec3(pos, v)));
    inputs_.push_back(std::move(in));
  }
}

// max_triangles: the cap as if every other unit kept its input count (so that it does not
// depend on which units finished first); apply_refinement checks the total in unit order.
void UnitConverter::refine(std::size_t max_triangles) {
  if (error_ || inputs_.empty()) return;
  try {
    std::vector<Patch> patches;
    for (const Input& in : inputs_) patches.push_back({in.positions, in.indices});
    RefineParams params;
    params.geometry = c_.g;
    params.radius = c_.radius;
    params.tolerance = c_.tolerance;
    params.max_edge = c_.max_edge;
    params.max_triangles = max_triangles;
    try {
      result_ = refine_triangles(patches, params, c_.refine);
    } catch (const Error& e) {
      throw Error(e.kind(), {c_.file, "meshes[" + std::to_string(u_.mesh) + "]"}, e.what(),
                  e.limit());
    }
    interpolated_.resize(inputs_.size());
    for (std::size_t k = 0; k < inputs_.size(); ++k) {
      const RefinedPatch& rp = result_.patches[k];
      if (!rp.new_vertices.empty())
        interpolated_[k] =
            interpolate(inputs_[k].prim, inputs_[k].kept, rp.new_vertices, rp.new_positions);
    }
  } catch (...) {
    error_ = std::current_exception();
  }
}

void UnitConverter::apply_refinement() {
  c_.pending_triangles -= triangles_in_;
  if (inputs_.empty()) {
    c_.committed_triangles += triangles_in_;
    return;
  }
  RefineResult& r = result_;
  std::size_t triangles_out = 0;
  for (const RefinedPatch& rp : r.patches) triangles_out += rp.indices.size() / 3;
  const std::size_t reserved = c_.committed_triangles + c_.pending_triangles;
  const std::size_t cap =
      c_.options.max_triangles > reserved ? c_.options.max_triangles - reserved : 0;
  if (triangles_out > cap)
    throw Error(ErrorKind::budget, {c_.file, "meshes[" + std::to_string(u_.mesh) + "]"},
                "refinement needs more than " + std::to_string(cap) + " triangles",
                Limit::triangles);
  if (r.nonmanifold_edges || r.degenerate_faces || r.duplicate_faces)
    c_.warn("meshes[" + std::to_string(u_.mesh) + "]: " + std::to_string(r.nonmanifold_edges) +
            " non-manifold edges, " + std::to_string(r.degenerate_faces) + " degenerate and " +
            std::to_string(r.duplicate_faces) +
            " duplicate (or reversed) triangles; all refined conformingly, none dropped");
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  for (std::size_t k = 0; k < inputs_.size(); ++k) {
    RefinedPatch& rp = r.patches[k];
    c_.committed_triangles += rp.indices.size() / 3;
    if (rp.new_vertices.empty()) {
      tinygltf::Primitive& p = mesh.primitives[inputs_[k].prim];
      if (flip_) {
        std::vector<std::uint32_t> idx(rp.indices.size());
        for (std::size_t i = 0; i < idx.size(); ++i)
          idx[i] = inputs_[k].kept[inputs_[k].indices[i]];
        p.indices = c_.replace_accessor(p.indices, AccessorData::from_indices(idx));
      }
      continue;
    }
    store(inputs_[k].prim, std::move(interpolated_[k]), std::move(rp.indices));
    rp = {};
  }
  inputs_ = {};
  interpolated_ = {};
}

// The tolerance at every morph target at weight 1 (docs/format.md, section 6): after the base
// pose, each target's pose (POSITION + the target's POSITION delta) is refined in turn, all
// triangle primitives of the unit together (shared edges split alike). A split vertex takes the
// midpoint of its parents in both poses, as the refiner's recipe blends them, so the base pose
// stays on its ideal surface and only gains splits.
void UnitConverter::refine_morph_targets_of_unit() {
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  if (c_.refine == Refine::none || c_.g == Geometry::euclidean || !(c_.tolerance > 0)) return;
  std::size_t targets = 0;
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi)
    if (active_[pi] && mode_of(mesh.primitives[pi]) == TINYGLTF_MODE_TRIANGLES)
      targets = std::max(targets, mesh.primitives[pi].targets.size());
  for (std::size_t k = 0; k < targets; ++k) {
    double deviation = 0;
    const std::string pose =
        "meshes[" + std::to_string(u_.mesh) + "] morph target " + std::to_string(k);
    refine_pose(
        pose,
        [&](const tinygltf::Primitive& p, std::span<const std::uint32_t> kept,
            std::span<const Vec3> base) {
          std::vector<Vec3> posed;
          if (k >= p.targets.size() || !p.targets[k].count("POSITION")) return posed;
          const AccessorData& delta = c_.scene.accessor(p.targets[k].at("POSITION"));
          if (delta.count != vertex_count(p))
            return posed;  // port_morph_targets names the mismatch
          for (std::size_t i = 0; i < kept.size(); ++i)
            posed.push_back(canonical_zero(base[i] + read_vec3(delta, kept[i])));
          return posed;
        },
        deviation);
    c_.record_pose(pose, deviation);
  }
  refine_skinned_poses_of_unit();
}

// The tolerance at the skinned poses (docs/format.md, section 6; skin_poses.h): each pose is
// refined like a morph target's, in rounds until one splits nothing.
void UnitConverter::refine_skinned_poses_of_unit() {
  if (c_.refine == Refine::none || c_.g == Geometry::euclidean || !(c_.tolerance > 0)) return;
  const SkinPoses poses(c_, u_);
  if (poses.size() == 0) return;
  std::vector<double> deviation(poses.size(), 0);
  bool converged = false;
  for (int round = 0; round < kSkinPoseRounds && !converged; ++round) {
    converged = true;
    for (std::size_t k = 0; k < poses.size(); ++k)
      converged &= !refine_pose(
          poses.name(k),
          [&](const tinygltf::Primitive& p, std::span<const std::uint32_t> kept,
              std::span<const Vec3> base) {
            return poses.posed(k, SkinPoses::influences(c_.scene, p, kept), base);
          },
          deviation[k]);
  }
  if (!converged)
    warn("meshes[" + std::to_string(u_.mesh) + "]: the skinned poses still split after " +
         std::to_string(kSkinPoseRounds) + " rounds; the tolerance may not hold in every pose");
  for (std::size_t k = 0; k < poses.size(); ++k) c_.record_pose(poses.name(k), deviation[k]);
}

// Refines the unit's triangle primitives in one pose: `posed(p, kept, base)` gives the posed
// positions of the vertices `kept` of primitive p (base: their positions now), or nothing for a
// primitive the pose leaves out. New vertices take the base positions their recipes blend.
// Returns whether vertices were added; `deviation` receives the pose's largest deviation.
template <typename Posed>
bool UnitConverter::refine_pose(const std::string& pose, const Posed& posed, double& deviation) {
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  struct Input {
    std::size_t prim;
    std::vector<std::uint32_t> kept, indices;
    std::vector<Vec3> base, posed;
  };
  std::vector<Input> inputs;
  std::size_t triangles_before = 0;
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    tinygltf::Primitive& p = mesh.primitives[pi];
    if (!active_[pi] || mode_of(p) != TINYGLTF_MODE_TRIANGLES) continue;
    const std::string where = prim_name(u_.mesh, pi);
    const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
    Input in;
    in.prim = pi;
    const std::vector<std::uint32_t> idx = indices_of(c_, p, pos.count, where);
    std::vector<std::uint32_t> remap(pos.count, UINT32_MAX);
    for (const std::uint32_t i : idx) remap[i] = 0;
    for (std::uint32_t i = 0; i < pos.count; ++i)
      if (remap[i] == 0) remap[i] = std::uint32_t(in.kept.size()), in.kept.push_back(i);
    for (const std::uint32_t i : idx) in.indices.push_back(remap[i]);
    for (const std::uint32_t v : in.kept) in.base.push_back(read_vec3(pos, v));
    in.posed = posed(p, std::span<const std::uint32_t>(in.kept), std::span<const Vec3>(in.base));
    if (in.posed.size() != in.base.size()) continue;
    triangles_before += idx.size() / 3;
    inputs.push_back(std::move(in));
  }
  deviation = -1;  // no pose here
  if (inputs.empty()) return false;
  std::vector<Patch> patches;
  for (const Input& in : inputs) patches.push_back({in.posed, in.indices});
  const RefineParams params =
      refine_params(c_.committed_triangles + c_.pending_triangles - triangles_before);
  RefineResult r;
  try {
    r = refine_triangles(patches, params, c_.refine);
  } catch (const Error& e) {
    throw Error(e.kind(), {c_.file, pose}, e.what(), e.limit());
  }
  deviation = r.max_deviation;
  bool split = false;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    RefinedPatch& rp = r.patches[j];
    c_.committed_triangles += rp.indices.size() / 3;
    c_.committed_triangles -= inputs[j].indices.size() / 3;
    if (rp.new_vertices.empty()) continue;
    split = true;
    // The base positions of the new vertices, by the same recipes.
    std::vector<Vec3> base = inputs[j].base;
    for (const VertexRecipe& v : rp.new_vertices)
      base.push_back(
          blend_position(base[v.parent[0]], base[v.parent[1]], base[v.parent[2]], v.w1, v.w2));
    const std::span<const Vec3> new_base(base.data() + inputs[j].base.size(),
                                         rp.new_vertices.size());
    store(inputs[j].prim, interpolate(inputs[j].prim, inputs[j].kept, rp.new_vertices, new_base),
          std::move(rp.indices));
    rp = {};
  }
  return split;
}

void UnitConverter::refine_lines_of(std::size_t prim) {
  tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  if (c_.refine == Refine::none || (c_.g == Geometry::euclidean && !std::isfinite(c_.max_edge)))
    return;
  const std::string where = prim_name(u_.mesh, prim);
  const std::size_t count = vertex_count(p);
  const std::vector<std::uint32_t> idx = indices_of(c_, p, count, where);
  std::vector<std::uint32_t> remap(count, UINT32_MAX), kept, local(idx.size());
  for (const std::uint32_t i : idx) remap[i] = 0;
  for (std::uint32_t i = 0; i < count; ++i)
    if (remap[i] == 0) remap[i] = std::uint32_t(kept.size()), kept.push_back(i);
  for (std::size_t i = 0; i < idx.size(); ++i) local[i] = remap[idx[i]];
  const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
  std::vector<Vec3> positions;
  for (const std::uint32_t v : kept) positions.push_back(canonical_zero(read_vec3(pos, v)));
  RefineParams params;
  params.geometry = c_.g;
  params.radius = c_.radius;
  params.tolerance = c_.tolerance;
  params.max_edge = c_.max_edge;
  params.max_triangles = c_.options.max_triangles;
  RefinedLines r;
  try {
    r = refine_lines(positions, local, mode_of(p), params, c_.refine);
  } catch (const Error& e) {
    throw Error(e.kind(), {c_.file, where}, e.what(), e.limit());
  }
  if (r.new_vertices.empty()) return;
  store(prim, interpolate(prim, kept, r.new_vertices, r.new_positions), std::move(r.indices));
}

}  // namespace

namespace {

// The accessors that units added, in the order of a run that finishes each unit before it
// prepares the next: the prepare phase of every unit comes first in convert_meshes, so its
// additions are moved behind those of the units before it (the same file for every thread
// count, and the same as when each unit ran alone).
struct AddedRange {
  std::size_t unit, begin, end;
};

void order_accessors_by_unit(Converter& c, std::size_t first, std::vector<AddedRange> ranges) {
  std::stable_sort(ranges.begin(), ranges.end(),
                   [](const AddedRange& a, const AddedRange& b) { return a.unit < b.unit; });
  const std::size_t total = c.doc.accessors.size();
  std::vector<int> remap(total);
  for (std::size_t i = 0; i < total; ++i) remap[i] = int(i);
  std::size_t next = first;
  bool moved = false;
  for (const AddedRange& r : ranges)
    for (std::size_t i = r.begin; i < r.end; ++i) moved |= next != i, remap[i] = int(next++);
  if (!moved) return;
  std::vector<tinygltf::Accessor> accessors(total - first);
  std::vector<AccessorData> data(total - first);
  for (std::size_t i = first; i < total; ++i) {
    accessors[remap[i] - first] = std::move(c.doc.accessors[i]);
    data[remap[i] - first] = std::move(c.scene.data[i]);
  }
  for (std::size_t i = first; i < total; ++i) {
    c.doc.accessors[i] = std::move(accessors[i - first]);
    c.scene.data[i] = std::move(data[i - first]);
  }
  auto map = [&](int acc) { return acc >= 0 && std::size_t(acc) < total ? remap[acc] : acc; };
  for_each_accessor_reference(c.doc, [&](int& acc) { acc = map(acc); });
  std::set<int> replaced;
  for (const int acc : c.replaced) replaced.insert(map(acc));
  c.replaced = std::move(replaced);
  for (auto& [key, ported] : c.ported) {
    ported.position4d = map(ported.position4d);
    ported.normal4d = map(ported.normal4d);
    ported.tangent4d = map(ported.tangent4d);
  }
  std::set<std::pair<int, int>> measured;
  for (const auto& [acc, node] : c.measured) measured.insert({map(acc), node});
  c.measured = std::move(measured);
}

}  // namespace

void convert_meshes(Converter& c) {
  const std::size_t first = c.doc.accessors.size();
  std::vector<AddedRange> added;
  std::vector<std::unique_ptr<UnitConverter>> units;
  for (std::size_t k = 0; k < c.units.size(); ++k) {
    const std::size_t begin = c.doc.accessors.size();
    units.push_back(std::make_unique<UnitConverter>(c, c.units[k]));
    units.back()->prepare();
    added.push_back({k, begin, c.doc.accessors.size()});
  }
  // Each unit's cap as if the others kept their input counts; finish checks the sum in order.
  const std::size_t reserved = c.committed_triangles + c.pending_triangles;
  parallel_for(c.options.threads, units.size(), [&](std::size_t k) {
    const std::size_t others = reserved - units[k]->triangles_in();
    units[k]->refine(c.options.max_triangles > others ? c.options.max_triangles - others : 0);
  });
  for (std::size_t k = 0; k < units.size(); ++k) {
    const std::size_t begin = c.doc.accessors.size();
    units[k]->finish();
    added.push_back({k, begin, c.doc.accessors.size()});
  }
  order_accessors_by_unit(c, first, std::move(added));
}

}  // namespace curvify::convert_detail
