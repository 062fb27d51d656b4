// The glTF scene made from what the OBJ and MTL files held: one mesh and node per group, one
// primitive per material and kind with its accessors, the warnings about attributes that only
// some vertices have, and the names and file names made UTF-8 for glTF's JSON.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "io_internal.h"
#include "obj_reader.h"

namespace curvify {
namespace io::obj {

namespace {

// A float accessor of `count` elements of `components` floats, element i written by
// fill(i, float*) straight into the accessor's bytes (a 1M-vertex file makes no extra copy).
template <class Fill>
AccessorData float_accessor(int components, std::size_t count, Fill fill) {
  AccessorData data;
  data.component_type = TINYGLTF_COMPONENT_TYPE_FLOAT;
  data.type = components == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_VEC3;
  data.count = count;
  data.bytes.resize(count * std::size_t(components) * sizeof(float));
  std::uint8_t* out = data.bytes.data();
  float element[3];
  for (std::size_t i = 0; i < count; ++i, out += std::size_t(components) * sizeof(float)) {
    fill(i, element);
    std::memcpy(out, element, std::size_t(components) * sizeof(float));
  }
  return data;
}

}  // namespace

void ObjReader::build_scene() {
  document_.asset.version = "2.0";
  document_.asset.generator = "curvify";
  scene_.source = file_;
  std::size_t missing_texcoords = 0, missing_normals = 0, zero_normals = 0;
  bool colours_out_of_range = false;

  tinygltf::Scene gltf_scene;
  for (const Group& group : groups_) {
    tinygltf::Mesh mesh;
    mesh.name = group.name;
    for (const std::size_t index : group.primitives) {
      PrimitiveBuilder& builder = primitives_[index];
      if (builder.indices.empty()) continue;
      builder.map.release();
      const std::vector<Corner>& vertices = builder.vertices;
      const std::size_t count = vertices.size();
      tinygltf::Primitive primitive;
      primitive.mode = builder.mode;
      if (!builder.material.empty()) primitive.material = material_index_.at(builder.material);

      primitive.attributes["POSITION"] =
          scene_.add_accessor(float_accessor(3, count, [&](std::size_t i, float* p) {
            std::memcpy(p, &positions_[3 * std::size_t(vertices[i].v)], 3 * sizeof(float));
          }));
      if (builder.with_normal > 0) {
        missing_normals += count - builder.with_normal;
        primitive.attributes["NORMAL"] =
            scene_.add_accessor(float_accessor(3, count, [&](std::size_t i, float* n) {
              if (vertices[i].vn == no_index) {
                n[0] = n[1] = n[2] = 0;
                return;
              }
              std::memcpy(n, &normals_[3 * std::size_t(vertices[i].vn)], 3 * sizeof(float));
              // glTF requires unit normals; those unit to float precision stay as read.
              const double length =
                  std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
              if (length == 0) {
                ++zero_normals;
              } else if (std::abs(length - 1) > 1e-6) {
                for (int c = 0; c < 3; ++c) n[c] = float(n[c] / length);
              }
            }));
      }
      if (builder.with_texcoord > 0) {
        missing_texcoords += count - builder.with_texcoord;
        primitive.attributes["TEXCOORD_0"] =
            scene_.add_accessor(float_accessor(2, count, [&](std::size_t i, float* t) {
              if (vertices[i].vt == no_index) {
                t[0] = t[1] = 0;
              } else {
                std::memcpy(t, &texcoords_[2 * std::size_t(vertices[i].vt)], 2 * sizeof(float));
              }
            }));
      }
      if (!has_color_.empty() &&
          std::any_of(vertices.begin(), vertices.end(),
                      [&](const Corner& c) { return has_color_[c.v] != 0; })) {
        primitive.attributes["COLOR_0"] =
            scene_.add_accessor(float_accessor(3, count, [&](std::size_t i, float* c) {
              std::memcpy(c, &colors_[3 * std::size_t(vertices[i].v)], 3 * sizeof(float));
              for (int k = 0; k < 3; ++k) {
                colours_out_of_range = colours_out_of_range || !(c[k] >= 0 && c[k] <= 1);
              }
            }));
      }
      primitive.indices = scene_.add_accessor(AccessorData::from_indices(builder.indices));
      mesh.primitives.push_back(std::move(primitive));
      builder = PrimitiveBuilder();  // release its memory early
    }
    if (mesh.primitives.empty()) continue;
    document_.meshes.push_back(std::move(mesh));
    tinygltf::Node node;
    node.name = group.name;
    node.mesh = int(document_.meshes.size() - 1);
    document_.nodes.push_back(std::move(node));
    gltf_scene.nodes.push_back(int(document_.nodes.size() - 1));
  }
  document_.scenes.push_back(std::move(gltf_scene));
  document_.defaultScene = 0;

  if (missing_texcoords > 0) {
    warn(name_ + ": " + std::to_string(missing_texcoords) +
         " vertices have no texture coordinate while other faces of their material do; set to "
         "(0, 0)");
  }
  if (missing_normals > 0) {
    warn(name_ + ": " + std::to_string(missing_normals) +
         " vertices have no normal while other faces of their material do; set to (0, 0, 0)");
  }
  if (zero_normals > 0) {
    warn(name_ + ": " + std::to_string(zero_normals) + " vertices have a zero-length normal");
  }
  if (colours_out_of_range) warn(name_ + ": vertex colours outside [0, 1] kept as read");
}

// Names and file names come from the OBJ and MTL bytes as written, often Latin-1 from
// older exporters; glTF's JSON must be UTF-8, so such strings are read as Latin-1.
void ObjReader::make_strings_utf8() {
  std::string example;
  auto fix = [&](std::string& s) {
    std::string utf8 = io::to_utf8(s);
    if (utf8 == s) return;
    if (example.empty()) example = utf8;
    s = std::move(utf8);
  };
  // Extras hold MTL statements kept as strings (and keys as written).
  std::function<void(tinygltf::Value&)> fix_value = [&](tinygltf::Value& v) {
    if (v.IsString()) {
      fix(v.Get<std::string>());
    } else if (v.IsArray()) {
      for (auto& e : v.Get<tinygltf::Value::Array>()) fix_value(e);
    } else if (v.IsObject()) {
      tinygltf::Value::Object fixed;
      for (auto& [key, e] : v.Get<tinygltf::Value::Object>()) {
        std::string k = key;
        fix(k);
        fix_value(e);
        fixed.emplace(std::move(k), std::move(e));
      }
      v = tinygltf::Value(std::move(fixed));
    }
  };
  for (auto& n : document_.nodes) fix(n.name);
  for (auto& m : document_.meshes) fix(m.name);
  for (auto& m : document_.materials) {
    fix(m.name);
    fix_value(m.extras);
  }
  for (auto& i : document_.images) {
    fix(i.name);
    fix(i.uri);
  }
  for (auto& t : document_.textures) fix(t.name);
  for (auto& a : document_.accessors) fix(a.name);
  if (!example.empty())
    warn(name_ + ": names or file names that are not UTF-8 were read as Latin-1 (e.g. " +
         in_quotes(example) + ")");
}

}  // namespace io::obj
}  // namespace curvify
