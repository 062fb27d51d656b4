// Attributes of vertices made by refinement: UVs, colours and custom float data are linear,
// normals and tangents renormalized, joints and weights merged into the largest influences and
// renormalized, integer data (ids) taken from the nearest parent, morph target deltas linear.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "convert_internal.h"
#include "curvify/parallel.h"

namespace curvify::convert_detail {

const AccessorData* VertexData::find(std::string_view name) const {
  for (const Attribute& a : attributes)
    if (a.name == name) return &a.data;
  return nullptr;
}

AccessorData* VertexData::find(std::string_view name) {
  for (Attribute& a : attributes)
    if (a.name == name) return &a.data;
  return nullptr;
}

std::size_t VertexData::count() const {
  if (const AccessorData* p = find("POSITION")) return p->count;
  return attributes.empty() ? 0 : attributes.front().data.count;
}

namespace {

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// Element access in double, with a fast path for float data.
struct Values {
  AccessorData& d;
  int n;
  bool is_float;
  explicit Values(AccessorData& data)
      : d(data),
        n(data.components()),
        is_float(data.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {}
  void read(std::size_t i, double* out) const {
    if (is_float) {
      float f[16];
      std::memcpy(f, d.bytes.data() + i * n * 4, std::size_t(n) * 4);
      for (int c = 0; c < n; ++c) out[c] = f[c];
    } else {
      for (int c = 0; c < n; ++c) out[c] = d.get(i, c);
    }
  }
  void write(std::size_t i, const double* in) {
    if (is_float) {
      float f[16];
      for (int c = 0; c < n; ++c) f[c] = float(in[c]);
      std::memcpy(d.bytes.data() + i * n * 4, f, std::size_t(n) * 4);
    } else {
      for (int c = 0; c < n; ++c) d.set(i, c, in[c]);
    }
  }
};

AccessorData start_output(const AccessorData& in, std::span<const std::uint32_t> kept,
                          std::size_t added) {
  AccessorData out;
  out.component_type = in.component_type;
  out.type = in.type;
  out.normalized = in.normalized;
  out.count = kept.size() + added;
  const std::size_t es = in.element_size();
  out.bytes.resize(out.count * es);
  for (std::size_t i = 0; i < kept.size(); ++i)
    std::memcpy(out.bytes.data() + i * es, in.bytes.data() + std::size_t(kept[i]) * es, es);
  return out;
}

enum class Kind { position, normal, tangent, nearest, linear };

Kind kind_of(std::string_view name, const AccessorData& d, bool target) {
  if (target) return Kind::linear;  // deltas
  if (name == "POSITION") return Kind::position;
  if (name == "NORMAL") return Kind::normal;
  if (name == "TANGENT") return Kind::tangent;
  const bool integer = d.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !d.normalized;
  return integer ? Kind::nearest : Kind::linear;
}

void interpolate(AccessorData& out, std::size_t first_new, std::span<const VertexRecipe> recipes,
                 Kind kind, std::span<const Vec3> new_positions) {
  Values v(out);
  double a[16], b[16], c[16], r[16];
  for (std::size_t k = 0; k < recipes.size(); ++k) {
    const VertexRecipe& rc = recipes[k];
    const std::size_t i = first_new + k;
    if (kind == Kind::position) {
      const Vec3 p = new_positions[k];
      r[0] = p.x, r[1] = p.y, r[2] = p.z;
      v.write(i, r);
      continue;
    }
    const double w[3] = {1.0 - rc.w1 - rc.w2, rc.w1, rc.w2};
    v.read(rc.parent[0], a);
    v.read(rc.parent[1], b);
    v.read(rc.parent[2], c);
    if (kind == Kind::nearest) {
      const double* src = w[1] > w[0] && w[1] >= w[2] ? b : (w[2] > w[0] && w[2] > w[1] ? c : a);
      v.write(i, src);
      continue;
    }
    for (int comp = 0; comp < v.n; ++comp)
      r[comp] = w[0] * a[comp] + w[1] * b[comp] + w[2] * c[comp];
    if (kind == Kind::normal || kind == Kind::tangent) {
      const double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
      if (len > 0) {
        for (int comp = 0; comp < 3; ++comp) r[comp] /= len;
      } else {
        for (int comp = 0; comp < 3; ++comp) r[comp] = a[comp];
      }
      if (kind == Kind::tangent && v.n == 4) r[3] = r[3] < 0 ? -1.0 : r[3] > 0 ? 1.0 : a[3];
    }
    v.write(i, r);
  }
}

// JOINTS_s / WEIGHTS_s, all sets together: the union of the parents' influences, summed per
// joint, the largest 4 * sets kept (ties: lower joint), renormalized to sum 1.
void interpolate_skin(std::vector<AccessorData*>& joints, std::vector<AccessorData*>& weights,
                      std::size_t first_new, std::span<const VertexRecipe> recipes) {
  const std::size_t sets = joints.size();
  std::vector<std::pair<double, double>> influences;  // (joint, weight)
  for (std::size_t k = 0; k < recipes.size(); ++k) {
    const VertexRecipe& rc = recipes[k];
    const double w[3] = {1.0 - rc.w1 - rc.w2, rc.w1, rc.w2};
    influences.clear();
    for (int p = 0; p < 3; ++p) {
      if (w[p] == 0) continue;
      for (std::size_t s = 0; s < sets; ++s)
        for (int c = 0; c < 4; ++c) {
          const double weight = weights[s]->get(rc.parent[p], c) * w[p];
          if (weight <= 0) continue;
          const double joint = joints[s]->get(rc.parent[p], c);
          auto it = std::find_if(influences.begin(), influences.end(),
                                 [&](const auto& x) { return x.first == joint; });
          if (it == influences.end())
            influences.push_back({joint, weight});
          else
            it->second += weight;
        }
    }
    std::sort(influences.begin(), influences.end(), [](const auto& x, const auto& y) {
      return x.second != y.second ? x.second > y.second : x.first < y.first;
    });
    if (influences.size() > 4 * sets) influences.resize(4 * sets);
    double total = 0;
    for (const auto& x : influences) total += x.second;
    const std::size_t i = first_new + k;
    // Quantized weights: round, then give the rounding remainder to the largest, so that the
    // stored weights still sum to exactly one.
    const bool quantized = weights[0]->component_type != TINYGLTF_COMPONENT_TYPE_FLOAT;
    const double qmax = weights[0]->component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 255
                        : weights[0]->component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                            ? 65535
                            : 1;
    std::vector<double> values(4 * sets, 0.0), ids(4 * sets, 0.0);
    for (std::size_t j = 0; j < influences.size(); ++j) {
      ids[j] = influences[j].first;
      values[j] = total > 0 ? influences[j].second / total : 0;
    }
    if (quantized && total > 0) {
      double sum = 0;
      for (double& x : values) x = std::round(x * qmax), sum += x;
      values[0] += qmax - sum;
      for (double& x : values) x /= qmax;
    }
    for (std::size_t s = 0; s < sets; ++s)
      for (int c = 0; c < 4; ++c) {
        joints[s]->set(i, c, ids[s * 4 + c]);
        weights[s]->set(i, c, values[s * 4 + c]);
      }
  }
}

}  // namespace

VertexData interpolate_vertices(const VertexSource& in, std::span<const std::uint32_t> kept,
                                std::span<const VertexRecipe> recipes,
                                std::span<const Vec3> new_positions, unsigned threads) {
  // The arrays first, then each attribute's interpolation as a task of its own (they write
  // disjoint arrays; skin sets together), on up to `threads` threads.
  VertexData out;
  std::vector<std::pair<const AccessorData*, AccessorData*>> arrays;
  for (const auto& a : in.attributes) out.attributes.push_back({a.name, {}});
  for (const auto& target : in.targets) {
    auto& t = out.targets.emplace_back();
    for (const auto& a : target) t.push_back({a.name, {}});
  }
  for (std::size_t i = 0; i < in.attributes.size(); ++i)
    arrays.push_back({in.attributes[i].data, &out.attributes[i].data});
  for (std::size_t t = 0; t < in.targets.size(); ++t)
    for (std::size_t i = 0; i < in.targets[t].size(); ++i)
      arrays.push_back({in.targets[t][i].data, &out.targets[t][i].data});
  parallel_for(threads, arrays.size(), [&](std::size_t i) {
    *arrays[i].second = start_output(*arrays[i].first, kept, recipes.size());
  });

  const std::size_t first_new = kept.size();
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < in.attributes.size(); ++i) {
    const auto& a = in.attributes[i];
    if (starts_with(a.name, "JOINTS_") || starts_with(a.name, "WEIGHTS_")) continue;
    tasks.push_back([&, i] {
      interpolate(out.attributes[i].data, first_new, recipes, kind_of(a.name, *a.data, false),
                  new_positions);
    });
  }
  // Skin influences: sets that have both JOINTS_s and WEIGHTS_s (VEC4).
  std::vector<AccessorData*> joints, weights;
  for (int s = 0;; ++s) {
    AccessorData* j = out.find("JOINTS_" + std::to_string(s));
    AccessorData* w = out.find("WEIGHTS_" + std::to_string(s));
    if (!j || !w) break;
    joints.push_back(j), weights.push_back(w);
  }
  if (!joints.empty())
    tasks.push_back([&] { interpolate_skin(joints, weights, first_new, recipes); });
  // Unpaired JOINTS/WEIGHTS sets (invalid glTF, but keep them defined): nearest parent.
  for (auto& a : out.attributes)
    if ((starts_with(a.name, "JOINTS_") || starts_with(a.name, "WEIGHTS_")) &&
        std::find(joints.begin(), joints.end(), &a.data) == joints.end() &&
        std::find(weights.begin(), weights.end(), &a.data) == weights.end())
      tasks.push_back(
          [&] { interpolate(a.data, first_new, recipes, Kind::nearest, new_positions); });
  for (auto& target : out.targets)
    for (auto& a : target)
      tasks.push_back(
          [&] { interpolate(a.data, first_new, recipes, Kind::linear, new_positions); });
  parallel_for(threads, tasks.size(), [&](std::size_t i) { tasks[i](); });
  return out;
}

}  // namespace curvify::convert_detail
