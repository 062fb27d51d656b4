// The consistency checks of the scene model (curvify/scene.h) that every reader runs before it
// trusts a document and every writer runs before it lays one out.
#include <algorithm>
#include <string>
#include <string_view>

#include "curvify/node_tree.h"
#include "curvify/scene.h"
#include "scene_internal.h"

namespace curvify {

using scene_detail::index_name;
using scene_detail::load;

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

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "an unknown type";
  }
}

// The attribute types glTF 2.0 (section 3.7.2.1) fixes and the converter, inspector and viewer
// read component by component. TEXCOORD_n and COLOR_n are interpolated whatever their width, so
// they are left to the validator.
int required_type(const std::string& name, bool target) {
  auto numbered = [&](std::string_view prefix) {
    return name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
           name.find_first_not_of("0123456789", prefix.size()) == std::string::npos;
  };
  if (name == "POSITION" || name == "NORMAL") return TINYGLTF_TYPE_VEC3;
  if (name == "TANGENT") return target ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
  if (!target && (numbered("JOINTS_") || numbered("WEIGHTS_"))) return TINYGLTF_TYPE_VEC4;
  return 0;
}

// An attribute's type against required_type; `label` names it in the error (targets[k].NAME).
void check_attribute_type(const Scene& scene, const std::string& where, const std::string& label,
                          const std::string& name, int index, bool target) {
  const int type = required_type(name, target);
  const int have = scene.data[std::size_t(index)].type;
  if (type != 0 && have != type)
    throw Error(where + ": attribute " + label + " (" +
                index_name("accessors", std::size_t(index)) + ") is " + type_name(have) +
                ", glTF requires " + type_name(type));
}

void check_inverse_bind_matrices(const Scene& scene, const std::string& what) {
  const auto& m = scene.document;
  for (std::size_t i = 0; i < m.skins.size(); ++i) {
    const auto& skin = m.skins[i];
    if (skin.inverseBindMatrices < 0) continue;
    const AccessorData& d = scene.data[std::size_t(skin.inverseBindMatrices)];
    const auto where = what + ": " + index_name("skins", i) + ": inverseBindMatrices (" +
                       index_name("accessors", std::size_t(skin.inverseBindMatrices)) + ") ";
    if (d.type != TINYGLTF_TYPE_MAT4 || d.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
      throw Error(where + "is " + type_name(d.type) + ", glTF requires MAT4 float");
    if (d.count < skin.joints.size())
      throw Error(where + "has " + std::to_string(d.count) + " matrices for " +
                  std::to_string(skin.joints.size()) + " joints");
  }
}

// glTF 2.0, section 5.6 (animation samplers and channels): times are SCALAR floats; a channel's
// output has its path's type (translation and scale VEC3, rotation VEC4, weights SCALAR, one per
// morph target) and one value per time, three with CUBICSPLINE (in-tangent, value, out-tangent).
// Everything that samples an animation relies on these, so a file that breaks them is refused.
void check_animations(const Scene& scene, const std::string& what) {
  const auto& m = scene.document;
  for (std::size_t i = 0; i < m.animations.size(); ++i) {
    const auto& anim = m.animations[i];
    for (std::size_t j = 0; j < anim.channels.size(); ++j) {
      const auto& ch = anim.channels[j];
      if (ch.sampler < 0 || std::size_t(ch.sampler) >= anim.samplers.size()) continue;
      const auto& sampler = anim.samplers[std::size_t(ch.sampler)];
      const auto where = what + ": " + index_name("animations", i) + "." +
                         index_name("channels", j) + " (" + ch.target_path + ", " +
                         index_name("samplers", std::size_t(ch.sampler)) + "): ";
      const AccessorData& input = scene.data[std::size_t(sampler.input)];
      const AccessorData& output = scene.data[std::size_t(sampler.output)];
      if (input.type != TINYGLTF_TYPE_SCALAR ||
          input.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
        throw Error(where + "input " + index_name("accessors", std::size_t(sampler.input)) +
                    " is not SCALAR float (times in seconds)");
      int type = 0;
      std::size_t per_key = 1;
      if (ch.target_path == "translation" || ch.target_path == "scale") {
        type = TINYGLTF_TYPE_VEC3;
      } else if (ch.target_path == "rotation") {
        type = TINYGLTF_TYPE_VEC4;
      } else if (ch.target_path == "weights") {
        type = TINYGLTF_TYPE_SCALAR;
        const int mesh = ch.target_node >= 0 && std::size_t(ch.target_node) < m.nodes.size()
                             ? m.nodes[std::size_t(ch.target_node)].mesh
                             : -1;
        per_key = 0;
        if (mesh >= 0 && std::size_t(mesh) < m.meshes.size() &&
            !m.meshes[std::size_t(mesh)].primitives.empty())
          per_key = m.meshes[std::size_t(mesh)].primitives[0].targets.size();
        if (per_key == 0)
          throw Error(where + "the target node has no mesh with morph targets to weigh");
      } else {
        throw Error(where + "path '" + ch.target_path +
                    "' is not translation, rotation, scale or weights");
      }
      if (output.type != type)
        throw Error(where + "output " + index_name("accessors", std::size_t(sampler.output)) +
                    " is " + type_name(output.type) + ", a " + ch.target_path + " channel needs " +
                    type_name(type));
      const std::size_t stride = sampler.interpolation == "CUBICSPLINE" ? 3 : 1;
      if (output.count != input.count * stride * per_key)
        throw Error(where + "output " + index_name("accessors", std::size_t(sampler.output)) +
                    " has " + std::to_string(output.count) + " elements, expected " +
                    std::to_string(input.count) + " times x " + std::to_string(stride) +
                    (per_key > 1 ? " x " + std::to_string(per_key) + " targets" : "") + " = " +
                    std::to_string(input.count * stride * per_key));
    }
  }
}

}  // namespace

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
      for (const auto& [name, index] : p.attributes) {
        check_attribute_type(scene, where, name, name, index, false);
        check_count(name, index);
      }
      for (std::size_t k = 0; k < p.targets.size(); ++k)
        for (const auto& [name, index] : p.targets[k]) {
          const std::string label = index_name("targets", k) + "." + name;
          check_attribute_type(scene, where, label, name, index, true);
          check_count(label, index);
        }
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
  check_inverse_bind_matrices(scene, what);
  check_animations(scene, what);
}

}  // namespace curvify
