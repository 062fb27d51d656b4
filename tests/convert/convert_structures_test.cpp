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

TEST(ConvertStructures, VehicleOfSeveralPrimitivesPerMeshMeetsTheFormat) {
  for (const Placement placement : {Placement::object, Placement::world}) {
    for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
      SCOPED_TRACE(std::string(geometry_name(g)) + " " + std::string(placement_name(placement)));
      Scene first = vehicle_scene(), second = vehicle_scene();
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

Vec3 element3(const AccessorData& d, std::size_t i) {
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2)};
}

TEST(ConvertStructures, MorphTargetsFollowRefinement) {
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
    SCOPED_TRACE(geometry_name(g));
    Scene s = morphing_scene(), again = morphing_scene();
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
      ASSERT_EQ(p.targets.size(), std::size_t(kMorphTargets));
      for (int k = 0; k < kMorphTargets; ++k) {
        const AccessorData& dp = s.accessor(p.targets[k].at("POSITION"));
        const AccessorData& dn = s.accessor(p.targets[k].at("NORMAL"));
        ASSERT_EQ(dp.count, pos.count);
        ASSERT_EQ(dn.count, pos.count);
        for (std::size_t v = 0; v < pos.count; ++v, ++checked) {
          const Vec3 x = element3(pos, v);
          EXPECT_LT(length(element3(dp, v) - position_delta(k).apply(x)), 2e-6)
              << "target " << k << " vertex " << v;
          EXPECT_LT(length(element3(dn, v) - normal_delta(k).apply(x)), 2e-6)
              << "target " << k << " vertex " << v;
        }
      }
    }
    // Refinement added vertices, and each carries all its targets.
    EXPECT_GT(checked, std::size_t(kMorphTargets) * 3 * 36);
  }
}

// A UV sphere of radius r around c with its smooth (radial) normals.
MeshSpec ball(Vec3 c, double r, int slices, int stacks) {
  MeshSpec m;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j <= slices; ++j) {
      const double theta = std::numbers::pi * i / stacks, phi = 2 * std::numbers::pi * j / slices;
      const Vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta),
                   std::sin(theta) * std::sin(phi)};
      const Vec3 p = c + n * r;
      m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
      m.normals.insert(m.normals.end(), {float(n.x), float(n.y), float(n.z)});
    }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = std::uint32_t(i * (slices + 1) + j),
                          b = a + std::uint32_t(slices + 1);
      if (i > 0) m.indices.insert(m.indices.end(), {a, a + 1, b});
      if (i < stacks - 1) m.indices.insert(m.indices.end(), {a + 1, b + 1, b});
    }
  return m;
}

// The worst angle (degrees) between a stored normal (F n4, in the node's frame) and the true normal
// of the ported surface, found by finite differences of the exponential map alone: the
// metric-orthogonal complement, at exp(X), of the chords exp(X + e u) - exp(X - e u) of two
// directions u in the flat surface. Also returns the worst angle parallel transport (Eq. 30) of the
// same normal would have had.
struct NormalAngles {
  double stored = 0, transported = 0;
  std::size_t vertices = 0;
};

NormalAngles normal_angles(const Scene& s) {
  const auto& root = s.document.extensions.at(std::string(curved_space::kExtension));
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
      if (auto e = p.extensions.find(std::string(curved_space::kExtension));
          e != p.extensions.end())
        F = matrix(e->second.Get("frame"));
      const AccessorData& P = s.accessor(p.attributes.at("POSITION"));
      const AccessorData& N = s.accessor(p.attributes.at("NORMAL"));
      const AccessorData& N4 = s.accessor(p.attributes.at("_NORMAL4D"));
      for (std::size_t i = 0; i < P.count; ++i, ++out.vertices) {
        const Vec3 local{P.get(i, 0), P.get(i, 1), P.get(i, 2)};
        const Vec3 X = local / R;
        const Vec3 n = normalize(Vec3{N.get(i, 0), N.get(i, 1), N.get(i, 2)});
        const Vec3 u = normalize(cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0})),
                   v = cross(n, u);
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
          return std::asin(std::min(1.0, std::sqrt(std::max(0.0, hu * hu + hv * hv) / hh))) * 180 /
                 std::numbers::pi;
        };
        const Vec4 stored = (F * Vec4{N4.get(i, 0), N4.get(i, 1), N4.get(i, 2), N4.get(i, 3)});
        out.stored = std::max(out.stored, angle_to_surface(stored));
        out.transported =
            std::max(out.transported, angle_to_surface(transport_from_origin(g, x, n).v));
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
