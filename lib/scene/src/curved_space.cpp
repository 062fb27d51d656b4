// Reading and writing the CURVIFY_curved_space extension objects (curvify/curved_space.h).
#include "curvify/curved_space.h"

#include <algorithm>
#include <cmath>

namespace curvify {

std::string_view placement_name(Placement p) {
  return p == Placement::object ? "object" : "world";
}

std::optional<Placement> parse_placement(std::string_view name) {
  if (name == "object") return Placement::object;
  if (name == "world") return Placement::world;
  return std::nullopt;
}

namespace curved_space {

namespace {

const tinygltf::Value* find(const tinygltf::ExtensionMap& extensions) {
  const auto it = extensions.find(std::string(kExtension));
  return it == extensions.end() ? nullptr : &it->second;
}

std::optional<Mat4> matrix_field(const tinygltf::ExtensionMap& extensions, const char* key) {
  const tinygltf::Value* object = find(extensions);
  if (!object || !object->IsObject() || !object->Has(key)) return std::nullopt;
  return matrix_from_value(object->Get(key));
}

void set_matrix_field(tinygltf::ExtensionMap& extensions, const char* key, const Mat4& m) {
  tinygltf::Value::Object object;
  if (const tinygltf::Value* old = find(extensions); old && old->IsObject())
    object = old->Get<tinygltf::Value::Object>();
  object[key] = matrix_value(m);
  extensions[std::string(kExtension)] = tinygltf::Value(std::move(object));
}

}  // namespace

bool is_curved(const tinygltf::Model& document) {
  return find(document.extensions) != nullptr;
}

std::optional<Root> read_root(const tinygltf::Model& document, const std::string& what) {
  const tinygltf::Value* object = find(document.extensions);
  if (!object) return std::nullopt;
  const std::string at = what + ": extensions." + std::string(kExtension);
  if (!object->IsObject()) throw Error(at + ": not an object");
  auto text = [&](const char* key) -> std::string {
    if (!object->Has(key) || !object->Get(key).IsString())
      throw Error(at + "." + key + ": missing or not a string");
    return object->Get(key).Get<std::string>();
  };
  Root root;
  const std::string geometry = text("geometry");
  const std::optional<Geometry> g = parse_geometry(geometry);
  if (!g) throw Error(at + ".geometry: unknown geometry '" + geometry + "'");
  root.geometry = *g;
  const tinygltf::Value& radius = object->Get("radius");
  if (!radius.IsNumber() || !(radius.GetNumberAsDouble() > 0) ||
      !std::isfinite(radius.GetNumberAsDouble()))
    throw Error(at + ".radius: missing or not a positive number");
  root.radius = radius.GetNumberAsDouble();
  const std::string placement = text("placement");
  const std::optional<Placement> p = parse_placement(placement);
  if (!p) throw Error(at + ".placement: unknown placement '" + placement + "'");
  root.placement = *p;
  const std::string mapping = text("mapping");
  if (mapping != "exponential")
    throw Error(at + ".mapping: unknown mapping '" + mapping +
                "' (this version reads exponential)");
  root.version = 1;
  if (object->Has("version")) {
    const tinygltf::Value& v = object->Get("version");
    const double n = v.IsNumber() ? v.GetNumberAsDouble() : 0;
    if (!(n >= 1) || n != std::floor(n)) throw Error(at + ".version: not a positive integer");
    if (n > kVersion)
      throw Error(at + ".version " + std::to_string(std::int64_t(n)) +
                  " is newer than this reader (" + std::to_string(kVersion) + ")");
    root.version = int(n);
  }
  if (object->Has("tolerance")) {
    const tinygltf::Value& t = object->Get("tolerance");
    if (!t.IsNumber() || !(t.GetNumberAsDouble() >= 0))
      throw Error(at + ".tolerance: not a number >= 0");
    root.tolerance = t.GetNumberAsDouble();
  }
  return root;
}

void write_root(tinygltf::Model& document, const Root& root) {
  tinygltf::Value::Object object;
  object["geometry"] = tinygltf::Value(std::string(geometry_name(root.geometry)));
  object["radius"] = tinygltf::Value(root.radius);
  object["placement"] = tinygltf::Value(std::string(placement_name(root.placement)));
  object["mapping"] = tinygltf::Value(std::string("exponential"));
  object["version"] = tinygltf::Value(root.version);
  if (root.tolerance) object["tolerance"] = tinygltf::Value(*root.tolerance);
  const std::string name(kExtension);
  document.extensions[name] = tinygltf::Value(std::move(object));
  auto& used = document.extensionsUsed;
  if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
  std::erase(document.extensionsRequired, name);
}

tinygltf::Value matrix_value(const Mat4& m) {
  tinygltf::Value::Array a;
  a.reserve(16);
  for (const double v : m.m) a.emplace_back(v + 0.0);  // no "-0.0" in the JSON
  return tinygltf::Value(std::move(a));
}

std::optional<Mat4> matrix_from_value(const tinygltf::Value& v) {
  if (!v.IsArray() || v.ArrayLen() != 16) return std::nullopt;
  Mat4 m;
  for (int i = 0; i < 16; ++i) {
    if (!v.Get(i).IsNumber()) return std::nullopt;
    m.m[std::size_t(i)] = v.Get(i).GetNumberAsDouble();
  }
  return m;
}

std::optional<Mat4> node_matrix(const tinygltf::Node& node) {
  return matrix_field(node.extensions, "matrix");
}

void set_node_matrix(tinygltf::Node& node, const Mat4& m) {
  set_matrix_field(node.extensions, "matrix", m);
}

std::optional<Mat4> primitive_frame(const tinygltf::Primitive& primitive) {
  return matrix_field(primitive.extensions, "frame");
}

void set_primitive_frame(tinygltf::Primitive& primitive, const std::optional<Mat4>& frame) {
  if (frame)
    set_matrix_field(primitive.extensions, "frame", *frame);
  else
    primitive.extensions.erase(std::string(kExtension));
}

std::optional<std::vector<Mat4>> skin_inverse_bind_matrices(const tinygltf::Skin& skin,
                                                            const std::string& what) {
  const tinygltf::Value* object = find(skin.extensions);
  if (!object) return std::nullopt;
  const std::string at = what + ".extensions." + std::string(kExtension);
  if (!object->IsObject()) throw Error(at + ": not an object");
  if (!object->Has("inverseBindMatrices")) return std::nullopt;
  const tinygltf::Value& list = object->Get("inverseBindMatrices");
  if (!list.IsArray() || list.ArrayLen() != skin.joints.size())
    throw Error(at + ".inverseBindMatrices: not an array of " + std::to_string(skin.joints.size()) +
                " matrices (one per joint)");
  std::vector<Mat4> out;
  out.reserve(list.ArrayLen());
  for (std::size_t j = 0; j < list.ArrayLen(); ++j) {
    const std::optional<Mat4> m = matrix_from_value(list.Get(int(j)));
    if (!m) throw Error(at + ".inverseBindMatrices[" + std::to_string(j) + "]: not 16 numbers");
    out.push_back(*m);
  }
  return out;
}

void set_skin_inverse_bind_matrices(tinygltf::Skin& skin, std::span<const Mat4> matrices) {
  tinygltf::Value::Array list;
  list.reserve(matrices.size());
  for (const Mat4& m : matrices) list.push_back(matrix_value(m));
  tinygltf::Value::Object object;
  object["inverseBindMatrices"] = tinygltf::Value(std::move(list));
  skin.extensions[std::string(kExtension)] = tinygltf::Value(std::move(object));
}

std::optional<Vec4> morph_position_delta(Geometry g, const Vec4& p0, const Vec4& pk) {
  if (g == Geometry::euclidean) return pk - p0;
  const double L = curvature_sign(g);
  const double s = L * metric_dot(g, p0, pk);
  if (!(s > 0) || !std::isfinite(s)) return std::nullopt;
  return pk / s - p0;
}

void remove(tinygltf::Model& document) {
  const std::string name(kExtension);
  document.extensions.erase(name);
  std::erase(document.extensionsUsed, name);
  std::erase(document.extensionsRequired, name);
  for (tinygltf::Node& node : document.nodes) node.extensions.erase(name);
  for (tinygltf::Mesh& mesh : document.meshes)
    for (tinygltf::Primitive& primitive : mesh.primitives) {
      primitive.extensions.erase(name);
      for (const std::string_view attribute : kAttributes) {
        primitive.attributes.erase(std::string(attribute));
        for (auto& target : primitive.targets) target.erase(std::string(attribute));
      }
    }
  for (tinygltf::Skin& skin : document.skins) skin.extensions.erase(name);
}

}  // namespace curved_space
}  // namespace curvify
