// The scene model: typed access to accessor data, and the consistency checks that every
// reader runs before it trusts a document and every writer runs before it lays one out.
#include "curvify/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>

#include "curvify/node_tree.h"

namespace curvify {

namespace {
std::string joined(const ErrorPlace& place, const std::string& detail) {
  std::string text;
  for (const std::string* part : {&place.file, &place.where, &detail})
    if (!part->empty()) text += (text.empty() ? "" : ": ") + *part;
  return text;
}
}  // namespace

Error::Error(ErrorKind kind, ErrorPlace place, std::string detail, Limit limit)
    : std::runtime_error(joined(place, detail)),
      kind_(kind),
      limit_(limit),
      place_(std::move(place)),
      detail_(std::move(detail)) {}

namespace detail {
void check_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "curvify: internal error: CURVIFY_CHECK(%s) failed at %s:%d\n", condition,
               file, line);
  std::abort();
}
}  // namespace detail

int component_count(int accessor_type) {
  switch (accessor_type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

namespace {

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <typename T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

// Normalized integers after glTF 2.0, section 3.11 ("Animations", normalized values):
// unsigned c / (2^n - 1), signed max(c / (2^(n-1) - 1), -1).
template <typename T>
double decode_normalized(T v) {
  constexpr double max = double(std::numeric_limits<T>::max());
  return std::max(double(v) / max, -1.0);
}

template <typename T>
T encode_integer(double v, bool normalized) {
  constexpr double lo = double(std::numeric_limits<T>::lowest());
  constexpr double hi = double(std::numeric_limits<T>::max());
  if (std::isnan(v)) return T(0);
  if (normalized) v = std::clamp(v, std::is_signed_v<T> ? -1.0 : 0.0, 1.0) * hi;
  return T(std::clamp(std::round(v), lo, hi));
}

std::string index_name(std::string_view kind, std::size_t i) {
  return std::string(kind) + "[" + std::to_string(i) + "]";
}

void check_element(const AccessorData& a, std::size_t i, int c) {
  if (i >= a.count || c < 0 || c >= a.components())
    throw Error("AccessorData: element " + std::to_string(i) + " component " + std::to_string(c) +
                " is out of range (count " + std::to_string(a.count) + ", " +
                std::to_string(a.components()) + " components)");
}

}  // namespace

double AccessorData::get(std::size_t i, int c) const {
  check_element(*this, i, c);
  const std::uint8_t* p = bytes.data() + (i * std::size_t(components()) + std::size_t(c)) *
                                             std::size_t(component_size(component_type));
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return load<double>(p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      auto v = load<std::int8_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      auto v = load<std::uint8_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      auto v = load<std::int16_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      auto v = load<std::uint16_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      auto v = load<std::int32_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      auto v = load<std::uint32_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    default:
      throw Error("AccessorData: unknown component type " + std::to_string(component_type));
  }
}

void AccessorData::set(std::size_t i, int c, double v) {
  check_element(*this, i, c);
  std::uint8_t* p = bytes.data() + (i * std::size_t(components()) + std::size_t(c)) *
                                       std::size_t(component_size(component_type));
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      store(p, float(v));
      break;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      store(p, v);
      break;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      store(p, encode_integer<std::int8_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      store(p, encode_integer<std::uint8_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      store(p, encode_integer<std::int16_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      store(p, encode_integer<std::uint16_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_INT:
      store(p, encode_integer<std::int32_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      store(p, encode_integer<std::uint32_t>(v, normalized));
      break;
    default:
      throw Error("AccessorData: unknown component type " + std::to_string(component_type));
  }
}

AccessorData AccessorData::from_floats(int type, std::span<const float> values) {
  const int n = component_count(type);
  if (n == 0)
    throw Error("AccessorData::from_floats: unknown accessor type " + std::to_string(type));
  if (values.size() % std::size_t(n) != 0)
    throw Error("AccessorData::from_floats: " + std::to_string(values.size()) +
                " values are not a whole number of " + std::to_string(n) + "-component elements");
  AccessorData a;
  a.component_type = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / std::size_t(n);
  const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
  a.bytes.assign(p, p + values.size_bytes());
  return a;
}

AccessorData AccessorData::from_indices(std::span<const std::uint32_t> indices) {
  AccessorData a;
  a.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = indices.size();
  const auto* p = reinterpret_cast<const std::uint8_t*>(indices.data());
  a.bytes.assign(p, p + indices.size_bytes());
  return a;
}

std::vector<double> AccessorData::to_doubles() const {
  const int n = components();
  std::vector<double> out(count * std::size_t(n));
  if (component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    // The common case without a per-component switch.
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = load<float>(bytes.data() + 4 * k);
    return out;
  }
  for (std::size_t i = 0; i < count; ++i)
    for (int c = 0; c < n; ++c) out[i * std::size_t(n) + std::size_t(c)] = get(i, c);
  return out;
}

std::vector<std::uint32_t> AccessorData::to_indices() const {
  if (type != TINYGLTF_TYPE_SCALAR || normalized)
    throw Error("AccessorData::to_indices: data is not unnormalized SCALAR integers");
  std::vector<std::uint32_t> out(count);
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      for (std::size_t i = 0; i < count; ++i) out[i] = bytes[i];
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      for (std::size_t i = 0; i < count; ++i) out[i] = load<std::uint16_t>(bytes.data() + 2 * i);
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      if (count > 0) std::memcpy(out.data(), bytes.data(), count * 4);
      break;
    default:
      throw Error("AccessorData::to_indices: component type " + std::to_string(component_type) +
                  " is not an unsigned integer type");
  }
  return out;
}

int Scene::add_accessor(AccessorData values, const std::string& name) {
  tinygltf::Accessor a;
  a.bufferView = -1;
  a.byteOffset = 0;
  a.componentType = values.component_type;
  a.type = values.type;
  a.normalized = values.normalized;
  a.count = values.count;
  a.name = name;
  document.accessors.push_back(std::move(a));
  data.push_back(std::move(values));
  return int(document.accessors.size() - 1);
}

const AccessorData& Scene::accessor(int index) const {
  if (index < 0 || std::size_t(index) >= data.size())
    throw Error("accessor index " + std::to_string(index) + " is out of range (" +
                std::to_string(data.size()) + " accessors)");
  return data[std::size_t(index)];
}

AccessorData& Scene::accessor(int index) {
  return const_cast<AccessorData&>(std::as_const(*this).accessor(index));
}

namespace {

// Checks one reference: `index` must be -1 (when optional) or within [0, size).
class RefChecker {
 public:
  explicit RefChecker(const std::string& what) : what_(what) {}

  void operator()(const std::string& where, const char* field, int index, std::size_t size,
                  const char* kind, bool optional = true) const {
    if (optional && index == -1) return;
    if (index < 0 || std::size_t(index) >= size)
      throw Error(what_ + ": " + where + ": " + field + " refers to " + kind + "[" +
                  std::to_string(index) + "] but there are " + std::to_string(size) + " " + kind);
  }

 private:
  const std::string& what_;
};

void check_node_forest(const tinygltf::Model& m, const std::string& what, const RefChecker& ref) {
  const std::size_t n = m.nodes.size();
  const NodeTree tree = node_tree(m);
  if (!tree.problems.empty()) {
    const NodeTree::Problem& p = tree.problems.front();
    const auto where = index_name("nodes", std::size_t(p.node));
    switch (p.kind) {
      case NodeTree::Problem::Kind::child_out_of_range:
        ref(where, "children", p.child, n, "nodes", false);  // throws
        break;
      case NodeTree::Problem::Kind::own_child:
        throw Error(what + ": " + where + ": node is its own child (cycle)");
      case NodeTree::Problem::Kind::second_parent:
        throw Error(what + ": " + index_name("nodes", std::size_t(p.child)) +
                    ": node has two parents (" +
                    index_name("nodes", std::size_t(tree.parent[std::size_t(p.child)])) + " and " +
                    where + ")");
    }
  }
  if (tree.order.size() == n) return;
  // The first node no root reaches: its parent links climb into a cycle, which is listed parent
  // to child from the node where they close it, at most 16 nodes of it (a cycle may hold them
  // all).
  std::vector<char> reached(n, 0), climbed(n, 0);
  for (const int i : tree.order) reached[std::size_t(i)] = 1;
  std::size_t i = 0;
  while (reached[i]) ++i;
  while (!climbed[i]) climbed[i] = 1, i = std::size_t(tree.parent[i]);
  std::vector<std::size_t> cycle;
  for (std::size_t j = std::size_t(tree.parent[i]); j != i; j = std::size_t(tree.parent[j]))
    cycle.push_back(j);
  std::reverse(cycle.begin(), cycle.end());
  std::string loop = index_name("nodes", i);
  const std::size_t shown = std::min<std::size_t>(cycle.size(), 16);
  for (std::size_t k = 0; k < shown; ++k) loop += " -> " + index_name("nodes", cycle[k]);
  loop += shown < cycle.size() ? " -> ... (" + std::to_string(cycle.size() + 1) + " nodes)"
                               : " -> " + index_name("nodes", i);
  throw Error(what + ": " + index_name("nodes", i) + ": node hierarchy has a cycle (" + loop + ")");
}

int int_member(const tinygltf::Value& v, const char* key) {
  if (!v.IsObject() || !v.Has(key)) return -1;
  const auto& x = v.Get(key);
  if (!x.IsNumber()) return -2;
  return x.IsInt() ? x.Get<int>() : int(x.Get<double>());
}

void check_texture_info(const RefChecker& ref, const std::string& where, const char* field,
                        int index, std::size_t textures) {
  ref(where, field, index, textures, "textures");
}

}  // namespace

void check_document(const tinygltf::Model& m, const std::string& what) {
  const RefChecker ref(what);
  for (std::size_t i = 0; i < m.bufferViews.size(); ++i)
    ref(index_name("bufferViews", i), "buffer", m.bufferViews[i].buffer, m.buffers.size(),
        "buffers", false);
  for (std::size_t i = 0; i < m.accessors.size(); ++i) {
    const auto& a = m.accessors[i];
    const auto where = index_name("accessors", i);
    ref(where, "bufferView", a.bufferView, m.bufferViews.size(), "bufferViews");
    if (a.sparse.isSparse) {
      ref(where, "sparse.indices.bufferView", a.sparse.indices.bufferView, m.bufferViews.size(),
          "bufferViews", false);
      ref(where, "sparse.values.bufferView", a.sparse.values.bufferView, m.bufferViews.size(),
          "bufferViews", false);
    }
  }
  for (std::size_t i = 0; i < m.images.size(); ++i)
    ref(index_name("images", i), "bufferView", m.images[i].bufferView, m.bufferViews.size(),
        "bufferViews");
  for (std::size_t i = 0; i < m.textures.size(); ++i) {
    const auto where = index_name("textures", i);
    ref(where, "source", m.textures[i].source, m.images.size(), "images");
    ref(where, "sampler", m.textures[i].sampler, m.samplers.size(), "samplers");
  }
  for (std::size_t i = 0; i < m.materials.size(); ++i) {
    const auto& mat = m.materials[i];
    const auto where = index_name("materials", i);
    const std::size_t t = m.textures.size();
    check_texture_info(ref, where, "pbrMetallicRoughness.baseColorTexture.index",
                       mat.pbrMetallicRoughness.baseColorTexture.index, t);
    check_texture_info(ref, where, "pbrMetallicRoughness.metallicRoughnessTexture.index",
                       mat.pbrMetallicRoughness.metallicRoughnessTexture.index, t);
    check_texture_info(ref, where, "normalTexture.index", mat.normalTexture.index, t);
    check_texture_info(ref, where, "occlusionTexture.index", mat.occlusionTexture.index, t);
    check_texture_info(ref, where, "emissiveTexture.index", mat.emissiveTexture.index, t);
  }
  for (std::size_t i = 0; i < m.meshes.size(); ++i) {
    for (std::size_t j = 0; j < m.meshes[i].primitives.size(); ++j) {
      const auto& p = m.meshes[i].primitives[j];
      const auto where = index_name("meshes", i) + "." + index_name("primitives", j);
      for (const auto& [name, index] : p.attributes)
        ref(where, ("attributes." + name).c_str(), index, m.accessors.size(), "accessors", false);
      ref(where, "indices", p.indices, m.accessors.size(), "accessors");
      ref(where, "material", p.material, m.materials.size(), "materials");
      for (std::size_t k = 0; k < p.targets.size(); ++k)
        for (const auto& [name, index] : p.targets[k])
          ref(where, (index_name("targets", k) + "." + name).c_str(), index, m.accessors.size(),
              "accessors", false);
      if (p.mode < 0 || p.mode > 6)
        throw Error(what + ": " + where + ": mode " + std::to_string(p.mode) +
                    " is not a glTF primitive mode (0..6)");
    }
  }
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const auto& node = m.nodes[i];
    const auto where = index_name("nodes", i);
    ref(where, "mesh", node.mesh, m.meshes.size(), "meshes");
    ref(where, "skin", node.skin, m.skins.size(), "skins");
    ref(where, "camera", node.camera, m.cameras.size(), "cameras");
    if (auto it = node.extensions.find("KHR_lights_punctual"); it != node.extensions.end())
      ref(where, "extensions.KHR_lights_punctual.light", int_member(it->second, "light"),
          m.lights.size(), "lights", false);
    if (auto it = node.extensions.find("EXT_mesh_gpu_instancing"); it != node.extensions.end()) {
      const auto& attributes = it->second.Get("attributes");
      if (attributes.IsObject())
        for (const auto& key : attributes.Keys())
          ref(where, ("extensions.EXT_mesh_gpu_instancing.attributes." + key).c_str(),
              int_member(attributes, key.c_str()), m.accessors.size(), "accessors", false);
    }
  }
  check_node_forest(m, what, ref);
  for (std::size_t i = 0; i < m.skins.size(); ++i) {
    const auto& skin = m.skins[i];
    const auto where = index_name("skins", i);
    ref(where, "inverseBindMatrices", skin.inverseBindMatrices, m.accessors.size(), "accessors");
    ref(where, "skeleton", skin.skeleton, m.nodes.size(), "nodes");
    for (int joint : skin.joints) ref(where, "joints", joint, m.nodes.size(), "nodes", false);
  }
  for (std::size_t i = 0; i < m.animations.size(); ++i) {
    const auto& anim = m.animations[i];
    for (std::size_t j = 0; j < anim.samplers.size(); ++j) {
      const auto where = index_name("animations", i) + "." + index_name("samplers", j);
      ref(where, "input", anim.samplers[j].input, m.accessors.size(), "accessors", false);
      ref(where, "output", anim.samplers[j].output, m.accessors.size(), "accessors", false);
    }
    for (std::size_t j = 0; j < anim.channels.size(); ++j) {
      const auto where = index_name("animations", i) + "." + index_name("channels", j);
      ref(where, "sampler", anim.channels[j].sampler, anim.samplers.size(), "samplers", false);
      ref(where, "target.node", anim.channels[j].target_node, m.nodes.size(), "nodes");
    }
  }
  for (std::size_t i = 0; i < m.scenes.size(); ++i)
    for (int node : m.scenes[i].nodes)
      ref(index_name("scenes", i), "nodes", node, m.nodes.size(), "nodes", false);
  ref("document", "scene", m.defaultScene, m.scenes.size(), "scenes");
}

namespace {

std::uint32_t max_index(const AccessorData& a) {
  std::uint32_t best = 0;
  switch (a.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      for (std::size_t i = 0; i < a.count; ++i) best = std::max<std::uint32_t>(best, a.bytes[i]);
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      for (std::size_t i = 0; i < a.count; ++i)
        best = std::max<std::uint32_t>(best, load<std::uint16_t>(a.bytes.data() + 2 * i));
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      for (std::size_t i = 0; i < a.count; ++i)
        best = std::max(best, load<std::uint32_t>(a.bytes.data() + 4 * i));
      break;
    default:
      break;
  }
  return best;
}

}  // namespace

std::vector<std::uint32_t> triangle_list(int mode, const std::vector<std::uint32_t>& v) {
  if (mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) return v;
  const std::size_t n = v.size() >= 3 ? v.size() - 2 : 0;
  std::vector<std::uint32_t> tris;
  tris.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
      tris.insert(tris.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
    else
      tris.insert(tris.end(), {v[i + 1], v[i + 2], v[0]});
  }
  return tris;
}

void check_scene(const Scene& scene, const std::string& what) {
  const auto& m = scene.document;
  if (scene.data.size() != m.accessors.size())
    throw Error(what + ": scene has " + std::to_string(m.accessors.size()) + " accessors but " +
                std::to_string(scene.data.size()) + " data arrays");
  for (std::size_t i = 0; i < m.accessors.size(); ++i) {
    const auto& a = m.accessors[i];
    const auto& d = scene.data[i];
    const auto where = what + ": " + index_name("accessors", i) + ": ";
    if (component_count(a.type) == 0)
      throw Error(where + "type " + std::to_string(a.type) + " is not an accessor type");
    if (component_size(a.componentType) == 0)
      throw Error(where + "componentType " + std::to_string(a.componentType) +
                  " is not a component type");
    if (a.type != d.type || a.componentType != d.component_type || a.normalized != d.normalized)
      throw Error(where + "type, componentType or normalized differ from its data");
    if (a.count != d.count)
      throw Error(where + "count " + std::to_string(a.count) + " differs from its data (" +
                  std::to_string(d.count) + " elements)");
    if (d.bytes.size() != d.count * d.element_size())
      throw Error(where + "data holds " + std::to_string(d.bytes.size()) + " bytes, expected " +
                  std::to_string(d.count) + " x " + std::to_string(d.element_size()));
  }
  check_document(m, what);
  for (std::size_t i = 0; i < m.meshes.size(); ++i) {
    for (std::size_t j = 0; j < m.meshes[i].primitives.size(); ++j) {
      const auto& p = m.meshes[i].primitives[j];
      const auto where = what + ": " + index_name("meshes", i) + "." + index_name("primitives", j);
      std::size_t vertices = 0;
      std::string first;
      auto check_count = [&](const std::string& name, int accessor) {
        const std::size_t n = scene.data[std::size_t(accessor)].count;
        if (first.empty()) {
          vertices = n;
          first = name;
        } else if (n != vertices) {
          throw Error(where + ": attribute " + name + " has " + std::to_string(n) +
                      " elements but " + first + " has " + std::to_string(vertices));
        }
      };
      for (const auto& [name, index] : p.attributes) check_count(name, index);
      for (std::size_t k = 0; k < p.targets.size(); ++k)
        for (const auto& [name, index] : p.targets[k])
          check_count(index_name("targets", k) + "." + name, index);
      if (p.indices < 0) continue;
      const auto& idx = scene.data[std::size_t(p.indices)];
      if (idx.type != TINYGLTF_TYPE_SCALAR || idx.normalized ||
          (idx.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
           idx.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
           idx.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        throw Error(where + ": indices " + index_name("accessors", std::size_t(p.indices)) +
                    " are not SCALAR unsigned integers");
      if (idx.count > 0 && max_index(idx) >= vertices)
        throw Error(where + ": index " + std::to_string(max_index(idx)) + " in " +
                    index_name("accessors", std::size_t(p.indices)) +
                    " is not below the vertex count " + std::to_string(vertices));
    }
  }
}

}  // namespace curvify
