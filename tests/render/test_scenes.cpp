#include "test_scenes.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace curvify::testing {

namespace {

tinygltf::Value matrix_value(const Mat4& m) {
  tinygltf::Value::Array a;
  for (double v : m.m) a.push_back(tinygltf::Value(v));
  return tinygltf::Value(a);
}

tinygltf::Value object(std::initializer_list<std::pair<const std::string, tinygltf::Value>> items) {
  return tinygltf::Value(tinygltf::Value::Object(items));
}

// A mesh of one primitive from Euclidean positions (curved units around the origin) and their
// normals: POSITION (source units) for the fallback, _POSITION4D and _NORMAL4D ported.
int add_mesh(Scene& s, const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
             const std::vector<std::uint32_t>& indices, int material) {
  const auto& root = s.document.extensions.at("CURVIFY_curved_space");
  const Geometry g = *parse_geometry(root.Get("geometry").Get<std::string>());
  const double R = root.Get("radius").GetNumberAsDouble();
  std::vector<Vec4> p4(positions.size()), n4(positions.size());
  port_points_and_normals(g, positions, normals, p4, n4);
  std::vector<float> fp, f4, fn;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (double c : {positions[i].x, positions[i].y, positions[i].z}) fp.push_back(float(c * R));
    for (double c : {p4[i].x, p4[i].y, p4[i].z, p4[i].w}) f4.push_back(float(c));
    for (double c : {n4[i].x, n4[i].y, n4[i].z, n4[i].w}) fn.push_back(float(c));
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = material;
  prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, fp));
  prim.attributes["_POSITION4D"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, f4));
  prim.attributes["_NORMAL4D"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, fn));
  prim.indices = s.add_accessor(AccessorData::from_indices(indices));
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  s.document.meshes.push_back(mesh);
  return int(s.document.meshes.size() - 1);
}

}  // namespace

Scene curved_scene(Geometry g, double radius) {
  Scene s;
  s.document.asset.version = "2.0";
  s.document.extensionsUsed.push_back("CURVIFY_curved_space");
  s.document.extensions["CURVIFY_curved_space"] =
      object({{"geometry", tinygltf::Value(std::string(geometry_name(g)))},
              {"radius", tinygltf::Value(radius)},
              {"placement", tinygltf::Value(std::string("object"))},
              {"mapping", tinygltf::Value(std::string("exponential"))}});
  s.document.scenes.emplace_back();
  s.document.defaultScene = 0;
  return s;
}

int add_material(Scene& s, double r, double gr, double b, double roughness) {
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorFactor = {r, gr, b, 1};
  m.pbrMetallicRoughness.metallicFactor = 0;
  m.pbrMetallicRoughness.roughnessFactor = roughness;
  s.document.materials.push_back(m);
  return int(s.document.materials.size() - 1);
}

int add_sphere(Scene& s, double r, int material, int slices, int stacks) {
  std::vector<Vec3> positions, normals;
  std::vector<std::uint32_t> indices;
  const double pi = std::numbers::pi;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = pi * i / stacks;  // from +y
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * pi * j / slices;
      const Vec3 u{std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi)};
      positions.push_back(u * r);
      normals.push_back(u);
    }
  }
  indices = grid_indices(stacks, slices);  // counter-clockwise seen from outside
  return add_mesh(s, positions, normals, indices, material);
}

int add_plane(Scene& s, double a, int material, int n) {
  std::vector<Vec3> positions, normals;
  std::vector<std::uint32_t> indices;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      positions.push_back({-a + 2 * a * j / n, -a + 2 * a * i / n, 0});
      normals.push_back({0, 0, 1});
    }
  const auto at = [&](int i, int j) { return std::uint32_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      indices.insert(indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      indices.insert(indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  return add_mesh(s, positions, normals, indices, material);
}

int add_node(Scene& s, int mesh, const Isometry& M) {
  tinygltf::Node node;
  node.mesh = mesh;
  node.extensions["CURVIFY_curved_space"] = object({{"matrix", matrix_value(M.m)}});
  s.document.nodes.push_back(node);
  const int index = int(s.document.nodes.size() - 1);
  s.document.scenes[0].nodes.push_back(index);
  return index;
}

int add_point_light(Scene& s, const Isometry& M, double intensity) {
  tinygltf::Light light;
  light.type = "point";
  light.color = {1, 1, 1};
  light.intensity = intensity;
  s.document.lights.push_back(light);
  const int node = add_node(s, -1, M);
  s.document.nodes[std::size_t(node)].extensions["KHR_lights_punctual"] =
      object({{"light", tinygltf::Value(int(s.document.lights.size() - 1))}});
  return node;
}

std::vector<std::uint32_t> grid_indices(int rows, int cols) {
  std::vector<std::uint32_t> indices;
  const auto at = [&](int i, int j) { return std::uint32_t(i * (cols + 1) + j); };
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      indices.insert(indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      indices.insert(indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return indices;
}

Isometry move(Geometry g, const Vec3& X) { return translation(g, exp_map(g, X)); }

View camera(const Isometry& M, double yfov, double near, double far) {
  View v;
  v.world_from_camera = M;
  v.yfov = yfov;
  v.near = near;
  v.far = far;
  v.focus = 1;
  return v;
}

double covered_area(const Image& image) {
  double sum = 0;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) sum += std::clamp(image.rgba[i], 0.0f, 1.0f);
  return sum;
}

double row_coverage(const Image& image, int row) {
  double sum = 0;
  for (int x = 0; x < image.width; ++x) sum += std::clamp(image.pixel(x, row)[0], 0.0f, 1.0f);
  return sum;
}

double angular_radius(Geometry g, double r, double d) {
  switch (g) {
    case Geometry::hyperbolic: return std::asin(std::sinh(r) / std::sinh(d));
    case Geometry::elliptic:
    case Geometry::spherical: return std::asin(std::sin(r) / std::abs(std::sin(d)));
    case Geometry::euclidean: break;
  }
  return std::asin(r / d);
}

double pixels_of_angle(double alpha, double yfov, int height) {
  return std::tan(alpha) / std::tan(yfov / 2) * height / 2;
}

bool gl_available(std::string& why) {
  static std::unique_ptr<HeadlessContext> context;
  static std::string failure;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      context = std::make_unique<HeadlessContext>();
    } catch (const Error& e) {
      failure = e.what();
    }
  }
  why = failure;
  return context != nullptr;
}

}  // namespace curvify::testing
