// Building tiny scenes in memory for the converter's tests (convert_checks.h).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "convert_checks.h"

namespace curvify::test {

Scene empty_scene() {
  Scene s;
  s.document.asset.version = "2.0";
  s.document.scenes.emplace_back();
  s.document.defaultScene = 0;
  return s;
}

namespace {

tinygltf::Primitive make_primitive(Scene& s, const MeshSpec& m) {
  tinygltf::Primitive p;
  p.mode = m.mode;
  p.attributes["POSITION"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, m.positions));
  if (!m.normals.empty())
    p.attributes["NORMAL"] =
        s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, m.normals));
  if (!m.texcoords.empty())
    p.attributes["TEXCOORD_0"] =
        s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC2, m.texcoords));
  if (!m.indices.empty()) p.indices = s.add_accessor(AccessorData::from_indices(m.indices));
  for (std::size_t t = 0; t < m.target_positions.size(); ++t) {
    auto& target = p.targets.emplace_back();
    target["POSITION"] =
        s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, m.target_positions[t]));
    if (t < m.target_normals.size() && !m.target_normals[t].empty())
      target["NORMAL"] =
          s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, m.target_normals[t]));
  }
  return p;
}

}  // namespace

int add_primitive(Scene& s, int mesh, const MeshSpec& m) {
  auto& prims = s.document.meshes[mesh].primitives;
  prims.push_back(make_primitive(s, m));
  return int(prims.size() - 1);
}

int add_mesh(Scene& s, const MeshSpec& m) {
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(make_primitive(s, m));
  s.document.meshes.push_back(mesh);
  return int(s.document.meshes.size() - 1);
}

int add_node(Scene& s, int mesh, Vec3 t, Quat r, Vec3 scale, int parent) {
  tinygltf::Node n;
  n.mesh = mesh;
  if (!(t == Vec3{})) n.translation = {t.x, t.y, t.z};
  if (!(r.x == 0 && r.y == 0 && r.z == 0 && r.w == 1)) n.rotation = {r.x, r.y, r.z, r.w};
  if (!(scale == Vec3{1, 1, 1})) n.scale = {scale.x, scale.y, scale.z};
  s.document.nodes.push_back(n);
  const int index = int(s.document.nodes.size() - 1);
  if (parent >= 0)
    s.document.nodes[parent].children.push_back(index);
  else
    s.document.scenes[0].nodes.push_back(index);
  return index;
}

MeshSpec cube(Vec3 c, double size) {
  MeshSpec m;
  const double h = size / 2;
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (int sign = -1; sign <= 1; sign += 2) {
      const Vec3 n = axes[a] * double(sign);
      const Vec3 u = axes[(a + 1) % 3], v = axes[(a + 2) % 3] * double(sign);
      const std::uint32_t base = std::uint32_t(m.positions.size() / 3);
      const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& k : corners) {
        const Vec3 p = c + n * h + u * (k[0] * h) + v * (k[1] * h);
        m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
        m.normals.insert(m.normals.end(), {float(n.x), float(n.y), float(n.z)});
        m.texcoords.insert(m.texcoords.end(), {float((k[0] + 1) / 2), float((k[1] + 1) / 2)});
      }
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return m;
}

MeshSpec subdivided_box(Vec3 c, Vec3 size, int n) {
  MeshSpec m;
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double half[3] = {size.x / 2, size.y / 2, size.z / 2};
  for (int a = 0; a < 3; ++a)
    for (int sign = 1; sign >= -1; sign -= 2) {
      const Vec3 normal = axes[a] * double(sign);
      const int ua = (a + 1) % 3, va = (a + 2) % 3;
      // u x v = normal, so the triangles below wind outward.
      const Vec3 u = axes[ua], v = axes[va] * double(sign);
      const std::uint32_t base = std::uint32_t(m.positions.size() / 3);
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          const double fu = 2.0 * i / n - 1, fv = 2.0 * j / n - 1;
          const Vec3 p = c + normal * half[a] + u * (fu * half[ua]) + v * (fv * half[va]);
          m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
          m.normals.insert(m.normals.end(), {float(normal.x), float(normal.y), float(normal.z)});
          m.texcoords.insert(m.texcoords.end(), {float(i) / n, float(j) / n});
        }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const std::uint32_t q = base + std::uint32_t(i * (n + 1) + j),
                              r = q + std::uint32_t(n + 1);
          m.indices.insert(m.indices.end(), {q, r, r + 1, q, r + 1, q + 1});
        }
    }
  return m;
}

MeshSpec grid(Vec3 c, double size, int n) {
  MeshSpec m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Vec3 p = c + Vec3{(i / double(n) - 0.5) * size, 0, (j / double(n) - 0.5) * size};
      m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
      m.normals.insert(m.normals.end(), {0.f, 1.f, 0.f});
      m.texcoords.insert(m.texcoords.end(), {float(i) / n, float(j) / n});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const std::uint32_t a = std::uint32_t(i * (n + 1) + j), b = a + std::uint32_t(n + 1);
      m.indices.insert(m.indices.end(), {a, a + 1, b, b, a + 1, b + 1});
    }
  return m;
}

// --- scenes with the structures of real files ---------------------------------------------

Quat axis_angle(Vec3 axis, double radians) {
  const Vec3 a = normalize(axis) * std::sin(radians / 2);
  return {a.x, a.y, a.z, std::cos(radians / 2)};
}

int add_rotation_animation(Scene& s, std::initializer_list<int> nodes) {
  tinygltf::Animation anim;
  tinygltf::AnimationSampler sampler;
  sampler.input = s.add_accessor(
      AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, std::vector<float>{0, 0.5f, 1}));
  std::vector<float> keys;
  for (const double angle : {0.0, std::numbers::pi, 2 * std::numbers::pi}) {
    const Quat q = axis_angle({0, 0, 1}, angle);
    keys.insert(keys.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
  }
  sampler.output = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, keys));
  anim.samplers.push_back(sampler);
  for (const int node : nodes) {
    tinygltf::AnimationChannel ch;
    ch.sampler = 0;
    ch.target_node = node;
    ch.target_path = "rotation";
    anim.channels.push_back(ch);
  }
  s.document.animations.push_back(anim);
  return int(s.document.animations.size() - 1);
}

namespace {

// Vertex v of `from` (position, normal, texcoord) appended to m.
void append_vertex(MeshSpec& m, const MeshSpec& from, std::uint32_t v) {
  m.positions.insert(m.positions.end(), from.positions.begin() + v * 3,
                     from.positions.begin() + v * 3 + 3);
  m.normals.insert(m.normals.end(), from.normals.begin() + v * 3, from.normals.begin() + v * 3 + 3);
  m.texcoords.insert(m.texcoords.end(), from.texcoords.begin() + v * 2,
                     from.texcoords.begin() + v * 2 + 2);
}

}  // namespace

// The shape of a textured vehicle: one body mesh of three primitives (a large one and two
// small ones, each with its own vertices and material, sharing edges by position along the
// seams) on a child of a root node that turns Y-up into Z-up; a wheel mesh instanced by two
// grandchild nodes with a rotation; one animation on the wheels. The body is a closed box of
// subdivided faces: faces 0 to 3 are the large primitive, faces 4 and 5 the small ones.
Scene vehicle_scene() {
  Scene s = empty_scene();
  const MeshSpec box = subdivided_box({0, 0, 0}, {4, 1.5, 2}, 1);
  std::vector<MeshSpec> parts(3);
  const std::size_t per_face = box.indices.size() / 6;
  for (int face = 0; face < 6; ++face) {
    MeshSpec& m = parts[face < 4 ? 0 : face - 3];
    std::vector<std::int64_t> local(box.positions.size() / 3, -1);
    for (std::size_t i = face * per_face; i < (face + 1) * per_face; ++i) {
      const std::uint32_t v = box.indices[i];
      if (local[v] < 0) {
        local[v] = std::int64_t(m.positions.size() / 3);
        append_vertex(m, box, v);
      }
      m.indices.push_back(std::uint32_t(local[v]));
    }
  }
  const int body_mesh = add_mesh(s, parts[0]);
  for (int part = 1; part < 3; ++part) add_primitive(s, body_mesh, parts[part]);
  for (int part = 0; part < 3; ++part) {
    s.document.materials.emplace_back();
    s.document.materials.back().name = "part " + std::to_string(part);
    s.document.meshes[body_mesh].primitives[part].material = part;
  }
  const int wheel_mesh = add_mesh(s, cube({}, 0.6));
  const int root = add_node(s, -1, {}, axis_angle({1, 0, 0}, -std::numbers::pi / 2));
  const int car = add_node(s, body_mesh, {0.3, 0.6, 0.2}, {}, {1, 1, 1}, root);
  const Quat wheel_turn = axis_angle({0, 1, 0}, std::numbers::pi / 2);
  const int front = add_node(s, wheel_mesh, {1.5, -0.9, 0.9}, wheel_turn, {1, 1, 1}, car);
  const int back = add_node(s, wheel_mesh, {-1.5, -0.9, 0.9}, wheel_turn, {1, 1, 1}, car);
  add_rotation_animation(s, {front, back});
  return s;
}

// Morph targets whose deltas are affine functions of the base position, so that the right
// delta of any point of a triangle, and so of every vertex refinement adds, is known exactly:
// target k moves P by A_k P + b_k and its normal by c_k + D_k P.
AffineDelta position_delta(int k) {
  AffineDelta d;
  d.a = Mat4::identity();
  for (int i = 0; i < 3; ++i) d.a(i, i) = 0.05 * (k + 1) * (i == k % 3 ? 1 : -0.5);
  d.a(0, 1) = 0.02 * k, d.a(2, 0) = -0.03 * k;
  d.a(0, 3) = 0.1 * k, d.a(1, 3) = -0.05 * k, d.a(2, 3) = 0.01;
  d.a(3, 3) = 1;
  return d;
}

AffineDelta normal_delta(int k) {
  AffineDelta d;
  d.a = Mat4{};
  d.a(0, 0) = 0.01 * k, d.a(1, 2) = -0.02, d.a(2, 1) = 0.015 * k;
  d.a(0, 3) = 0.05, d.a(1, 3) = 0.02 * k, d.a(2, 3) = -0.03;
  return d;
}

Scene morphing_scene() {
  Scene s = empty_scene();
  const MeshSpec box = subdivided_box({0.5, 0, 0}, {4, 1.5, 2}, 1);
  std::vector<MeshSpec> parts(3);
  const std::size_t per_face = box.indices.size() / 6;
  for (int face = 0; face < 6; ++face) {
    MeshSpec& m = parts[face < 4 ? 0 : face - 3];
    for (std::size_t i = face * per_face; i < (face + 1) * per_face; ++i) {
      const std::uint32_t v = box.indices[i];
      m.indices.push_back(std::uint32_t(m.positions.size() / 3));
      append_vertex(m, box, v);
    }
  }
  for (MeshSpec& m : parts) {
    m.target_positions.resize(kMorphTargets);
    m.target_normals.resize(kMorphTargets);
    for (int k = 0; k < kMorphTargets; ++k)
      for (std::size_t v = 0; v < m.positions.size(); v += 3) {
        const Vec3 p{m.positions[v], m.positions[v + 1], m.positions[v + 2]};
        const Vec3 dp = position_delta(k).apply(p), dn = normal_delta(k).apply(p);
        m.target_positions[k].insert(m.target_positions[k].end(),
                                     {float(dp.x), float(dp.y), float(dp.z)});
        m.target_normals[k].insert(m.target_normals[k].end(),
                                   {float(dn.x), float(dn.y), float(dn.z)});
      }
  }
  const int mesh = add_mesh(s, parts[0]);
  for (int part = 1; part < 3; ++part) add_primitive(s, mesh, parts[part]);
  s.document.meshes[mesh].weights.assign(kMorphTargets, 0.0);
  add_node(s, mesh, {1, 0.5, 0}, axis_angle({0, 1, 1}, 0.7));
  tinygltf::Animation anim;
  tinygltf::AnimationSampler sampler;
  sampler.input =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, std::vector<float>{0, 1}));
  std::vector<float> weights(2 * kMorphTargets, 0.f);
  for (int k = 0; k < kMorphTargets; ++k) weights[kMorphTargets + k] = 1.f / (k + 1);
  sampler.output = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, weights));
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel ch;
  ch.sampler = 0;
  ch.target_node = 0;
  ch.target_path = "weights";
  anim.channels.push_back(ch);
  s.document.animations.push_back(anim);
  return s;
}

}  // namespace curvify::test
