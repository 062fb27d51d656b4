#include "test_scenes.h"

#include <algorithm>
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
  prim.attributes["_POSITION4D"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, f4));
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
      const Vec3 u{std::sin(theta) * std::sin(phi), std::cos(theta),
                   std::sin(theta) * std::cos(phi)};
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

Isometry move(Geometry g, const Vec3& X) {
  return translation(g, exp_map(g, X));
}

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
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    sum += std::clamp(image.rgba[i], 0.0f, 1.0f);
  return sum;
}

double row_coverage(const Image& image, int row) {
  double sum = 0;
  for (int x = 0; x < image.width; ++x) sum += std::clamp(image.pixel(x, row)[0], 0.0f, 1.0f);
  return sum;
}

double angular_radius(Geometry g, double r, double d) {
  switch (g) {
    case Geometry::hyperbolic:
      return std::asin(std::sinh(r) / std::sinh(d));
    case Geometry::elliptic:
    case Geometry::spherical:
      return std::asin(std::sin(r) / std::abs(std::sin(d)));
    case Geometry::euclidean:
      break;
  }
  return std::asin(r / d);
}

double pixels_of_angle(double alpha, double yfov, int height) {
  return std::tan(alpha) / std::tan(yfov / 2) * height / 2;
}

namespace {

// Appends an axis-aligned box (flat normals, 4 vertices a face, counter-clockwise outside).
void append_box(const Vec3& lo, const Vec3& hi, std::vector<float>& p, std::vector<float>& n,
                std::vector<std::uint32_t>& idx) {
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Vec3 centre = (lo + hi) * 0.5, half = (hi - lo) * 0.5;
  for (int a = 0; a < 3; ++a)
    for (double side : {-1.0, 1.0}) {
      const Vec3 normal = axes[a] * side;
      const Vec3 u = axes[(a + 1) % 3] * side, v = axes[(a + 2) % 3];  // u x v = normal
      const auto base = std::uint32_t(p.size() / 3);
      for (const auto& [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        const Vec3 x{centre.x + half.x * (normal.x + su * u.x + sv * v.x),
                     centre.y + half.y * (normal.y + su * u.y + sv * v.y),
                     centre.z + half.z * (normal.z + su * u.z + sv * v.z)};
        p.insert(p.end(), {float(x.x), float(x.y), float(x.z)});
        n.insert(n.end(), {float(normal.x), float(normal.y), float(normal.z)});
      }
      idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
}

// The quaternion of a rotation matrix given by its columns (Shepperd's method).
Quat quaternion_of(const Vec3& x, const Vec3& y, const Vec3& z) {
  const double m[3][3] = {{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}};
  const double trace = m[0][0] + m[1][1] + m[2][2];
  if (trace > 0) {
    const double s = 2 * std::sqrt(1 + trace);
    return {(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4};
  }
  if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[0][0] - m[1][1] - m[2][2]);
    return {s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s};
  }
  if (m[1][1] > m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[1][1] - m[0][0] - m[2][2]);
    return {(m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s};
  }
  const double s = 2 * std::sqrt(1 + m[2][2] - m[0][0] - m[1][1]);
  return {(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4, (m[1][0] - m[0][1]) / s};
}

}  // namespace

const char* plain_model_name(PlainModel model) {
  switch (model) {
    case PlainModel::box:
      return "box";
    case PlainModel::sphere:
      return "sphere";
    case PlainModel::bracket:
      return "bracket";
  }
  return "model";
}

Scene plain_model(PlainModel model, bool with_material) {
  std::vector<float> p, n;
  std::vector<std::uint32_t> idx;
  if (model == PlainModel::box) {
    append_box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, p, n, idx);
  } else if (model == PlainModel::bracket) {
    append_box({-0.9, -0.5, -0.5}, {0.9, -0.2, 0.5}, p, n, idx);
    append_box({-0.9, -0.2, -0.5}, {-0.6, 0.7, 0.5}, p, n, idx);
  } else {
    const int stacks = 24, slices = 48;
    for (int i = 0; i <= stacks; ++i)
      for (int j = 0; j <= slices; ++j) {
        const double th = std::numbers::pi * i / stacks, ph = 2 * std::numbers::pi * j / slices;
        const Vec3 u{std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph)};
        p.insert(p.end(), {float(0.6 * u.x), float(0.6 * u.y), float(0.6 * u.z)});
        n.insert(n.end(), {float(u.x), float(u.y), float(u.z)});
      }
    idx = grid_indices(stacks, slices);
  }
  Scene s;
  s.document.asset.version = "2.0";
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, p));
  prim.attributes["NORMAL"] = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, n));
  prim.indices = s.add_accessor(AccessorData::from_indices(idx));
  if (with_material) {
    tinygltf::Material m;
    m.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
    m.pbrMetallicRoughness.metallicFactor = 0;
    m.pbrMetallicRoughness.roughnessFactor = 0.5;
    s.document.materials.push_back(m);
    prim.material = 0;
  }
  s.document.meshes.emplace_back().primitives.push_back(prim);
  s.document.nodes.emplace_back().mesh = 0;
  s.document.scenes.emplace_back().nodes.push_back(0);
  s.document.defaultScene = 0;
  return s;
}

int add_camera(Scene& s, const Vec3& eye, const Vec3& target, double yfov, double znear,
               double zfar) {
  tinygltf::Camera cam;
  cam.type = "perspective";
  cam.perspective.yfov = yfov;
  cam.perspective.znear = znear;
  cam.perspective.zfar = zfar;
  s.document.cameras.push_back(cam);
  const Vec3 back = normalize(eye - target);
  const Vec3 right = normalize(cross(Vec3{0, 1, 0}, back));
  const Vec3 up = cross(back, right);
  const Quat q = quaternion_of(right, up, back);
  tinygltf::Node node;
  node.camera = int(s.document.cameras.size() - 1);
  node.translation = {eye.x, eye.y, eye.z};
  node.rotation = {q.x, q.y, q.z, q.w};
  s.document.nodes.push_back(node);
  s.document.scenes[0].nodes.push_back(int(s.document.nodes.size() - 1));
  return node.camera;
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
