// Scenes with the structures real files have, built here so that the suite needs no data:
// several primitives per mesh that share edges (material seams), nested and rotated
// transforms, instancing, animation, morph targets. Each is converted with default options,
// refined, and checked against docs/format.md (convert_checks.h), twice for determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "convert_checks.h"

namespace curvify::test {
namespace {

// Every accessor's bytes, in order: two conversions of the same scene must agree exactly.
std::vector<std::vector<std::uint8_t>> all_accessor_bytes(const Scene& s) {
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t i = 0; i < s.document.accessors.size(); ++i)
    out.push_back(s.accessor(int(i)).bytes);
  return out;
}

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

// The shape of a textured vehicle: one body mesh of three primitives (a large one and two
// small ones, each with its own vertices and material, sharing edges by position along the
// seams) on a child of a root node that turns Y-up into Z-up; a wheel mesh instanced by two
// grandchild nodes with a rotation; one animation on the wheels. The body is a closed box of
// subdivided faces: faces 0 to 3 are the large primitive, faces 4 and 5 the small ones.
Scene vehicle() {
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
        m.positions.insert(m.positions.end(), box.positions.begin() + v * 3,
                           box.positions.begin() + v * 3 + 3);
        m.normals.insert(m.normals.end(), box.normals.begin() + v * 3,
                         box.normals.begin() + v * 3 + 3);
        m.texcoords.insert(m.texcoords.end(), box.texcoords.begin() + v * 2,
                           box.texcoords.begin() + v * 2 + 2);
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

TEST(ConvertStructures, VehicleOfSeveralPrimitivesPerMeshMeetsTheFormat) {
  for (const Placement placement : {Placement::object, Placement::world}) {
    for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
      SCOPED_TRACE(std::string(geometry_name(g)) + " " + std::string(placement_name(placement)));
      Scene first = vehicle(), second = vehicle();
      ConvertOptions o;
      o.geometry = g;
      o.placement = placement;
      const ConvertReport r = convert_scene(first, o);
      convert_scene(second, o);
      // Refinement happened, on the seams too: the body's three primitives all grew.
      EXPECT_GT(r.triangles_out, r.triangles_in * 2);
      const CheckResult c = check_converted(first, r.tolerance);
      for (const auto& f : c.failures) ADD_FAILURE() << f;
      EXPECT_LE(c.max_deviation, r.tolerance * (1 + 1e-6));
      ASSERT_TRUE(r.max_deviation);
      EXPECT_LE(*r.max_deviation, r.tolerance);
      EXPECT_EQ(all_accessor_bytes(first), all_accessor_bytes(second));
      // The seams between the primitives stay closed (the box is closed by position).
      for (std::size_t m = 0; m < first.document.meshes.size(); ++m)
        EXPECT_EQ(boundary_edges(first, int(m)), 0u) << "mesh " << m;
    }
  }
}

// Morph targets whose deltas are affine functions of the base position, so that the right
// delta of any point of a triangle, and so of every vertex refinement adds, is known exactly:
// target k moves P by A_k P + b_k and its normal by c_k + D_k P.
struct AffineDelta {
  Mat4 a;  // upper-left 3x3 and last column used
  Vec3 apply(const Vec3& p) const { return (a * Vec4{p.x, p.y, p.z, 1}).xyz(); }
};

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

constexpr int kTargets = 8;

// A mesh of three primitives (a closed box split as in vehicle()) with kTargets morph targets,
// textures coordinates, and an animation of its weights, on a rotated node.
Scene morphing_box() {
  Scene s = empty_scene();
  const MeshSpec box = subdivided_box({0.5, 0, 0}, {4, 1.5, 2}, 1);
  std::vector<MeshSpec> parts(3);
  const std::size_t per_face = box.indices.size() / 6;
  for (int face = 0; face < 6; ++face) {
    MeshSpec& m = parts[face < 4 ? 0 : face - 3];
    for (std::size_t i = face * per_face; i < (face + 1) * per_face; ++i) {
      const std::uint32_t v = box.indices[i];
      m.indices.push_back(std::uint32_t(m.positions.size() / 3));
      m.positions.insert(m.positions.end(), box.positions.begin() + v * 3, box.positions.begin() + v * 3 + 3);
      m.normals.insert(m.normals.end(), box.normals.begin() + v * 3, box.normals.begin() + v * 3 + 3);
      m.texcoords.insert(m.texcoords.end(), box.texcoords.begin() + v * 2, box.texcoords.begin() + v * 2 + 2);
    }
  }
  for (MeshSpec& m : parts) {
    m.target_positions.resize(kTargets);
    m.target_normals.resize(kTargets);
    for (int k = 0; k < kTargets; ++k)
      for (std::size_t v = 0; v < m.positions.size(); v += 3) {
        const Vec3 p{m.positions[v], m.positions[v + 1], m.positions[v + 2]};
        const Vec3 dp = position_delta(k).apply(p), dn = normal_delta(k).apply(p);
        m.target_positions[k].insert(m.target_positions[k].end(), {float(dp.x), float(dp.y), float(dp.z)});
        m.target_normals[k].insert(m.target_normals[k].end(), {float(dn.x), float(dn.y), float(dn.z)});
      }
  }
  const int mesh = add_mesh(s, parts[0]);
  for (int part = 1; part < 3; ++part) add_primitive(s, mesh, parts[part]);
  s.document.meshes[mesh].weights.assign(kTargets, 0.0);
  add_node(s, mesh, {1, 0.5, 0}, axis_angle({0, 1, 1}, 0.7));
  tinygltf::Animation anim;
  tinygltf::AnimationSampler sampler;
  sampler.input = s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, std::vector<float>{0, 1}));
  std::vector<float> weights(2 * kTargets, 0.f);
  for (int k = 0; k < kTargets; ++k) weights[kTargets + k] = 1.f / (k + 1);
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

Vec3 element3(const AccessorData& d, std::size_t i) { return {d.get(i, 0), d.get(i, 1), d.get(i, 2)}; }

TEST(ConvertStructures, MorphTargetsFollowRefinement) {
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
    SCOPED_TRACE(geometry_name(g));
    Scene s = morphing_box(), again = morphing_box();
    ConvertOptions o;
    o.geometry = g;
    const ConvertReport r = convert_scene(s, o);
    convert_scene(again, o);
    EXPECT_GT(r.triangles_out, r.triangles_in * 2);
    const CheckResult c = check_converted(s, r.tolerance);
    for (const auto& f : c.failures) ADD_FAILURE() << f;
    EXPECT_EQ(all_accessor_bytes(s), all_accessor_bytes(again));
    ASSERT_EQ(s.document.meshes.size(), 1u);
    const auto& prims = s.document.meshes[0].primitives;
    ASSERT_EQ(prims.size(), 3u);
    std::size_t checked = 0;
    for (const auto& p : prims) {
      const AccessorData& pos = s.accessor(p.attributes.at("POSITION"));
      ASSERT_EQ(p.targets.size(), std::size_t(kTargets));
      for (int k = 0; k < kTargets; ++k) {
        const AccessorData& dp = s.accessor(p.targets[k].at("POSITION"));
        const AccessorData& dn = s.accessor(p.targets[k].at("NORMAL"));
        ASSERT_EQ(dp.count, pos.count);
        ASSERT_EQ(dn.count, pos.count);
        for (std::size_t v = 0; v < pos.count; ++v, ++checked) {
          const Vec3 x = element3(pos, v);
          EXPECT_LT(length(element3(dp, v) - position_delta(k).apply(x)), 2e-6) << "target " << k << " vertex " << v;
          EXPECT_LT(length(element3(dn, v) - normal_delta(k).apply(x)), 2e-6) << "target " << k << " vertex " << v;
        }
      }
    }
    // Refinement added vertices, and each carries all its targets.
    EXPECT_GT(checked, std::size_t(kTargets) * 3 * 36);
  }
}

// A UV sphere of radius r around c with its smooth (radial) normals.
MeshSpec ball(Vec3 c, double r, int slices, int stacks) {
  MeshSpec m;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j <= slices; ++j) {
      const double theta = std::numbers::pi * i / stacks, phi = 2 * std::numbers::pi * j / slices;
      const Vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      const Vec3 p = c + n * r;
      m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
      m.normals.insert(m.normals.end(), {float(n.x), float(n.y), float(n.z)});
    }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = std::uint32_t(i * (slices + 1) + j), b = a + std::uint32_t(slices + 1);
      if (i > 0) m.indices.insert(m.indices.end(), {a, a + 1, b});
      if (i < stacks - 1) m.indices.insert(m.indices.end(), {a + 1, b + 1, b});
    }
  return m;
}

// The worst angle (degrees) between a stored normal (F n4, in the node's frame) and the true normal of the ported surface, found by finite differences
// of the exponential map alone: the metric-orthogonal complement, at exp(X), of the chords
// exp(X + e u) - exp(X - e u) of two directions u in the flat surface. Also returns the worst
// angle parallel transport (Eq. 30) of the same normal would have had.
struct NormalAngles {
  double stored = 0, transported = 0;
  std::size_t vertices = 0;
};

NormalAngles normal_angles(const Scene& s) {
  const auto& root = s.document.extensions.at(std::string(kCurvedSpaceExtension));
  const Geometry g = *parse_geometry(root.Get("geometry").Get<std::string>());
  const double R = root.Get("radius").GetNumberAsDouble();
  auto matrix = [](const tinygltf::Value& v) {
    Mat4 m;
    for (int i = 0; i < 16; ++i) m.m[i] = v.Get(i).GetNumberAsDouble();
    return m;
  };
  NormalAngles out;
  // Object placement ports POSITION around the node's origin and world placement (which bakes
  // and flattens) ports it as it is: either way X = POSITION / R and F n4 is the normal there.
  for (const auto& mesh : s.document.meshes) {
    for (const auto& p : mesh.primitives) {
      Mat4 F = Mat4::identity();
      if (auto e = p.extensions.find(std::string(kCurvedSpaceExtension)); e != p.extensions.end())
        F = matrix(e->second.Get("frame"));
      const AccessorData& P = s.accessor(p.attributes.at("POSITION"));
      const AccessorData& N = s.accessor(p.attributes.at("NORMAL"));
      const AccessorData& N4 = s.accessor(p.attributes.at("_NORMAL4D"));
      for (std::size_t i = 0; i < P.count; ++i, ++out.vertices) {
        const Vec3 local{P.get(i, 0), P.get(i, 1), P.get(i, 2)};
        const Vec3 X = local / R;
        const Vec3 n = normalize(Vec3{N.get(i, 0), N.get(i, 1), N.get(i, 2)});
        const Vec3 u = normalize(cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0})), v = cross(n, u);
        const double e = 1e-6;
        const Vec4 du = exp_map(g, X + u * e).v - exp_map(g, X - u * e).v;
        Vec4 dv = exp_map(g, X + v * e).v - exp_map(g, X - v * e).v;
        // The map is not conformal: the images of u and v are not orthogonal; make them so.
        dv = dv - du * (metric_dot(g, dv, du) / metric_dot(g, du, du));
        const Point4 x = exp_map(g, X);
        // The angle between a vector and the surface's normal line: asin of its part in the
        // surface (spanned by du, dv) over its length.
        auto angle_to_surface = [&](const Vec4& have) {
          const double hu = metric_dot(g, have, du) / std::sqrt(metric_dot(g, du, du));
          const double hv = metric_dot(g, have, dv) / std::sqrt(metric_dot(g, dv, dv));
          const double hh = metric_dot(g, have, have);
          return std::asin(std::min(1.0, std::sqrt(std::max(0.0, hu * hu + hv * hv) / hh))) * 180 / std::numbers::pi;
        };
        const Vec4 stored = (F * Vec4{N4.get(i, 0), N4.get(i, 1), N4.get(i, 2), N4.get(i, 3)});
        out.stored = std::max(out.stored, angle_to_surface(stored));
        out.transported = std::max(out.transported, angle_to_surface(transport_from_origin(g, x, n).v));
      }
    }
  }
  return out;
}

// The two measured cases: a flat 20 x 20 floor 2 units below the origin at R = 4, and a
// ball 3 units out at R = 1 (world placement). Stored normals were 27 and 36 degrees off with
// parallel transport; the goal is 0.1 degrees.
TEST(ConvertStructures, StoredNormalsAreTheNormalsOfThePortedSurface) {
  for (const Placement placement : {Placement::object, Placement::world}) {
    for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
      SCOPED_TRACE(std::string(geometry_name(g)) + " " + std::string(placement_name(placement)));
      for (int scene = 0; scene < 2; ++scene) {
        Scene s = empty_scene();
        ConvertOptions o;
        o.geometry = g;
        o.placement = placement;
        o.refine = Refine::none;
        if (scene == 0) {
          add_mesh(s, grid({0, -2, 0}, 20, 40));
          add_node(s, 0);
          o.radius = g == Geometry::hyperbolic ? 4 : 5;
        } else {
          add_mesh(s, ball({0, 0, 0}, 0.5, 24, 12));
          add_node(s, 0, {3, 0, 0});
          o.radius = g == Geometry::hyperbolic ? 1 : 2.5;
        }
        convert_scene(s, o);
        const NormalAngles a = normal_angles(s);
        EXPECT_GT(a.vertices, 100u);
        EXPECT_LT(a.stored, 0.1) << (scene ? "ball" : "floor");
        // Object placement ports the ball around its own centre, where transport is nearly right.
        if (scene == 0 || placement == Placement::world) {
          EXPECT_GT(a.transported, 5.0) << "the scene must tell the rule from transport";
        }
        std::printf("[ normals  ] %s %s %s: stored %.2e degrees, transported would be %.1f\n",
                    scene ? "ball" : "floor", std::string(geometry_name(g)).c_str(),
                    std::string(placement_name(placement)).c_str(), a.stored, a.transported);
      }
    }
  }
}

}  // namespace
}  // namespace curvify::test
