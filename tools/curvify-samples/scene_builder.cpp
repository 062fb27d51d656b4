#include "scene_builder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "png.h"

namespace curvify::samples {
namespace {

tinygltf::Value light_ref(int light) {
  tinygltf::Value::Object o;
  o["light"] = tinygltf::Value(light);
  return tinygltf::Value(o);
}

// Unit quaternion (x,y,z,w) of the rotation whose columns are right, up, back.
std::array<double, 4> quaternion_from_basis(const Vec3d& r, const Vec3d& u, const Vec3d& b) {
  const double m00 = r[0], m11 = u[1], m22 = b[2];
  const double trace = m00 + m11 + m22;
  double x, y, z, w;
  if (trace > 0) {
    const double s = 0.5 / std::sqrt(trace + 1.0);
    w = 0.25 / s;
    x = (u[2] - b[1]) * s;
    y = (b[0] - r[2]) * s;
    z = (r[1] - u[0]) * s;
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m00 - m11 - m22);
    w = (u[2] - b[1]) / s;
    x = 0.25 * s;
    y = (u[0] + r[1]) / s;
    z = (b[0] + r[2]) / s;
  } else if (m11 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m11 - m00 - m22);
    w = (b[0] - r[2]) / s;
    x = (u[0] + r[1]) / s;
    y = 0.25 * s;
    z = (b[1] + u[2]) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m22 - m00 - m11);
    w = (r[1] - u[0]) / s;
    x = (b[0] + r[2]) / s;
    y = (b[1] + u[2]) / s;
    z = 0.25 * s;
  }
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  return {x / n, y / n, z / n, w / n};
}

Vec3d normalize(Vec3d v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

SceneBuilder::SceneBuilder(const std::string& scene_name) {
  auto& doc = scene_.document;
  doc.asset.version = "2.0";
  doc.asset.generator = "curvify-samples";
  tinygltf::Scene s;
  s.name = scene_name;
  doc.scenes.push_back(s);
  doc.defaultScene = 0;
}

int SceneBuilder::checker_texture(const std::string& name, int cells, std::array<int, 3> a,
                                  std::array<int, 3> b, int size) {
  std::vector<std::uint8_t> rgb(std::size_t(size * size * 3));
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const bool odd = ((x * cells / size) + (y * cells / size)) % 2;
      for (int c = 0; c < 3; ++c)
        rgb[std::size_t((y * size + x) * 3 + c)] = std::uint8_t(odd ? a[c] : b[c]);
    }
  auto& doc = scene_.document;
  tinygltf::Image image;
  image.name = name;
  image.mimeType = "image/png";
  image.uri = name + ".png";
  image.image = encode_png_rgb(size, size, rgb);
  doc.images.push_back(image);
  if (doc.samplers.empty()) {
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    doc.samplers.push_back(sampler);
  }
  tinygltf::Texture texture;
  texture.name = name;
  texture.source = int(doc.images.size()) - 1;
  texture.sampler = 0;
  doc.textures.push_back(texture);
  return int(doc.textures.size()) - 1;
}

int SceneBuilder::material(const std::string& name, Rgba base_color, double metallic,
                           double roughness, int base_texture, Vec3d emissive) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {base_color[0], base_color[1], base_color[2],
                                            base_color[3]};
  m.pbrMetallicRoughness.metallicFactor = metallic;
  m.pbrMetallicRoughness.roughnessFactor = roughness;
  m.pbrMetallicRoughness.baseColorTexture.index = base_texture;
  const double strength = std::max({emissive[0], emissive[1], emissive[2]});
  if (strength > 1.0) {
    m.emissiveFactor = {emissive[0] / strength, emissive[1] / strength, emissive[2] / strength};
    tinygltf::Value::Object o;
    o["emissiveStrength"] = tinygltf::Value(strength);
    m.extensions["KHR_materials_emissive_strength"] = tinygltf::Value(o);
    auto& used = scene_.document.extensionsUsed;
    if (std::find(used.begin(), used.end(), "KHR_materials_emissive_strength") == used.end())
      used.push_back("KHR_materials_emissive_strength");
  } else {
    m.emissiveFactor = {emissive[0], emissive[1], emissive[2]};
  }
  if (base_color[3] < 1.0) m.alphaMode = "BLEND";
  scene_.document.materials.push_back(m);
  return int(scene_.document.materials.size()) - 1;
}

int SceneBuilder::add_mesh(const std::string& name, const std::vector<float>& positions,
                           const std::vector<float>& normals, const std::vector<float>& uvs,
                           const std::vector<std::uint32_t>& indices, int material) {
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = material;
  prim.attributes["POSITION"] =
      scene_.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, positions));
  prim.attributes["NORMAL"] =
      scene_.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, normals));
  prim.attributes["TEXCOORD_0"] =
      scene_.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC2, uvs));
  prim.indices = scene_.add_accessor(AccessorData::from_indices(indices));
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(prim);
  scene_.document.meshes.push_back(mesh);
  return int(scene_.document.meshes.size()) - 1;
}

int SceneBuilder::box_mesh(const std::string& name, Vec3d half, int material, double uv_scale) {
  std::vector<float> p, n, t;
  std::vector<std::uint32_t> idx;
  // Each face: normal axis a with sign s; tangent axes u, v chosen so (u, v, normal) is
  // right-handed.
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      const std::uint32_t base = std::uint32_t(p.size() / 3);
      const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        double q[3];
        q[a] = s * half[a];
        q[u] = c[0] * half[u] * s;  // mirror u on the negative face to keep outward winding
        q[v] = c[1] * half[v];
        for (double x : q) p.push_back(float(x));
        for (int k = 0; k < 3; ++k) n.push_back(k == a ? float(s) : 0.0f);
        t.push_back(float((c[0] + 1) * half[u] / uv_scale));
        t.push_back(float((1 - c[1]) * half[v] / uv_scale));
      }
      for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) idx.push_back(base + k);
    }
  return add_mesh(name, p, n, t, idx, material);
}

int SceneBuilder::sphere_mesh(const std::string& name, double radius, int rings, int segments,
                              int material) {
  std::vector<float> p, n, t;
  std::vector<std::uint32_t> idx;
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      const double d[3] = {std::sin(theta) * std::cos(phi), std::cos(theta),
                           -std::sin(theta) * std::sin(phi)};
      for (double x : d) {
        p.push_back(float(radius * x));
        n.push_back(float(x));
      }
      t.push_back(float(double(j) / segments));
      t.push_back(float(double(i) / rings));
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const std::uint32_t a = std::uint32_t(i * (segments + 1) + j),
                          b = a + std::uint32_t(segments + 1);
      if (i != 0) idx.insert(idx.end(), {a, b, a + 1});
      if (i != rings - 1) idx.insert(idx.end(), {a + 1, b, b + 1});
    }
  return add_mesh(name, p, n, t, idx, material);
}

int SceneBuilder::node(const std::string& name, int mesh, Vec3d translation,
                       std::array<double, 4> rotation, Vec3d scale, int parent) {
  auto& doc = scene_.document;
  tinygltf::Node nd;
  nd.name = name;
  nd.mesh = mesh;
  if (translation != Vec3d{0, 0, 0})
    nd.translation = {translation[0], translation[1], translation[2]};
  if (rotation != std::array<double, 4>{0, 0, 0, 1})
    nd.rotation = {rotation[0], rotation[1], rotation[2], rotation[3]};
  if (scale != Vec3d{1, 1, 1}) nd.scale = {scale[0], scale[1], scale[2]};
  doc.nodes.push_back(nd);
  const int index = int(doc.nodes.size()) - 1;
  if (parent < 0)
    doc.scenes[0].nodes.push_back(index);
  else
    doc.nodes[std::size_t(parent)].children.push_back(index);
  return index;
}

int SceneBuilder::camera(const std::string& name, Vec3d eye, Vec3d target, double yfov_degrees,
                         double zfar) {
  auto& doc = scene_.document;
  tinygltf::Camera cam;
  cam.name = name;
  cam.type = "perspective";
  cam.perspective.yfov = yfov_degrees * std::numbers::pi / 180.0;
  cam.perspective.znear = 0.05;
  cam.perspective.zfar = zfar;
  cam.perspective.aspectRatio = 16.0 / 9.0;
  doc.cameras.push_back(cam);
  const Vec3d back = normalize({eye[0] - target[0], eye[1] - target[1], eye[2] - target[2]});
  const Vec3d right = normalize(cross({0, 1, 0}, back));
  const Vec3d up = cross(back, right);
  const int index = node(name, -1, eye, quaternion_from_basis(right, up, back));
  doc.nodes[std::size_t(index)].camera = int(doc.cameras.size()) - 1;
  return index;
}

int SceneBuilder::point_light(const std::string& name, Vec3d position, Vec3d color,
                              double intensity) {
  auto& doc = scene_.document;
  tinygltf::Light light;
  light.name = name;
  light.type = "point";
  light.color = {color[0], color[1], color[2]};
  light.intensity = intensity;
  doc.lights.push_back(light);
  const int index = node(name, -1, position);
  doc.nodes[std::size_t(index)].extensions["KHR_lights_punctual"] =
      light_ref(int(doc.lights.size()) - 1);
  if (std::find(doc.extensionsUsed.begin(), doc.extensionsUsed.end(), "KHR_lights_punctual") ==
      doc.extensionsUsed.end())
    doc.extensionsUsed.push_back("KHR_lights_punctual");
  return index;
}

void SceneBuilder::translation_path(const std::string& name, int node_index,
                                    const std::vector<Vec3d>& points, double seconds) {
  std::vector<float> times, values;
  for (std::size_t i = 0; i < points.size(); ++i) {
    times.push_back(float(seconds * double(i) / double(points.size() - 1)));
    for (double x : points[i]) values.push_back(float(x));
  }
  tinygltf::AnimationSampler sampler;
  sampler.input = scene_.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, times));
  sampler.output = scene_.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, values));
  sampler.interpolation = "LINEAR";
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = node_index;
  channel.target_path = "translation";
  tinygltf::Animation animation;
  animation.name = name;
  animation.samplers.push_back(sampler);
  animation.channels.push_back(channel);
  scene_.document.animations.push_back(animation);
}

std::array<double, 4> axis_angle(Vec3d axis, double radians) {
  const double s = std::sin(radians / 2);
  return {axis[0] * s, axis[1] * s, axis[2] * s, std::cos(radians / 2)};
}

int add_floats(Scene& scene, int type, const std::vector<float>& values) {
  return scene.add_accessor(AccessorData::from_floats(type, values));
}

void add_channel(Scene& scene, tinygltf::Animation& animation, int node, const std::string& path,
                 const std::vector<float>& times, int type, const std::vector<float>& values) {
  tinygltf::AnimationSampler sampler;
  sampler.input = add_floats(scene, TINYGLTF_TYPE_SCALAR, times);
  sampler.output = add_floats(scene, type, values);
  sampler.interpolation = "LINEAR";
  animation.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = int(animation.samplers.size()) - 1;
  channel.target_node = node;
  channel.target_path = path;
  animation.channels.push_back(channel);
}

void add_skin_attributes(Scene& scene, tinygltf::Primitive& primitive,
                         const std::vector<std::uint8_t>& joints,
                         const std::vector<float>& weights) {
  AccessorData j;
  j.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  j.type = TINYGLTF_TYPE_VEC4;
  j.count = joints.size() / 4;
  j.bytes = joints;
  primitive.attributes["JOINTS_0"] = scene.add_accessor(std::move(j));
  primitive.attributes["WEIGHTS_0"] = add_floats(scene, TINYGLTF_TYPE_VEC4, weights);
}

}  // namespace curvify::samples
