// Refinement cases for curvify_convert: adaptive and compact against the tolerance, seams,
// non-manifold and degenerate input, lines, skin attributes at new vertices, the limits.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "convert_checks.h"

namespace curvify::test {
namespace {

std::vector<Vec3> positions_of(const MeshSpec& m) {
  std::vector<Vec3> positions;
  for (std::size_t i = 0; i < m.positions.size(); i += 3)
    positions.push_back({m.positions[i], m.positions[i + 1], m.positions[i + 2]});
  return positions;
}

// The largest deviation (curved units) of a refined patch's triangles, recomputed.
double worst_deviation(const RefineParams& p, const std::vector<Vec3>& positions,
                       const RefinedPatch& out) {
  auto at = [&](std::uint32_t i) {
    return i < positions.size() ? positions[i] : out.new_positions[i - positions.size()];
  };
  double worst = 0;
  for (std::size_t t = 0; t < out.indices.size(); t += 3)
    worst = std::max(worst, triangle_deviation(p.geometry, p.radius, at(out.indices[t]),
                                               at(out.indices[t + 1]), at(out.indices[t + 2])));
  return worst;
}

// Refinement parameters at radius 10; max_triangles bounds a runaway (it stops with an error).
RefineParams refine_params(Geometry g, double tolerance, std::size_t max_triangles) {
  RefineParams p;
  p.geometry = g;
  p.radius = 10;
  p.tolerance = tolerance;
  p.max_triangles = max_triangles;
  return p;
}
// A large floor far from the origin, refined adaptively: every triangle meets the tolerance
// (recomputed by the check), the refinement is conforming (no boundary edge in the interior),
// seams by UV do not open, and adaptive needs far fewer triangles than uniform.
TEST(ConvertExact, FarFloorAdaptiveMeetsToleranceAndBeatsUniform) {
  std::size_t triangles[2];
  for (const Refine mode : {Refine::adaptive, Refine::uniform}) {
    Scene s = empty_scene();
    add_node(s, add_mesh(s, grid({30, -1, 0}, 40, 2)));
    ConvertOptions o;
    o.radius = 10;
    o.tolerance = 0.1;
    o.refine = mode;
    const ConvertReport r = convert_scene(s, o);
    ASSERT_TRUE(r.max_deviation);
    EXPECT_LE(*r.max_deviation, 0.1 * (1 + 1e-9));
    EXPECT_GT(r.triangles_out, 100 * r.triangles_in);
    const CheckResult c = check_converted(s, 0.1);
    for (const auto& f : c.failures) ADD_FAILURE() << f;
    EXPECT_NEAR(c.max_deviation, *r.max_deviation, 0.1 * 0.1);
    // Boundary edges by position lie on the square's border only.
    const auto& prim = s.document.meshes[0].primitives[0];
    const AccessorData& pos = s.accessor(prim.attributes.at("POSITION"));
    const auto idx = s.accessor(prim.indices).to_indices();
    std::map<std::pair<std::tuple<float, float, float>, std::tuple<float, float, float>>, int> uses;
    for (std::size_t t = 0; t < idx.size(); t += 3)
      for (int e = 0; e < 3; ++e) {
        auto key = [&](std::uint32_t v) {
          return std::make_tuple(float(pos.get(v, 0)), float(pos.get(v, 1)), float(pos.get(v, 2)));
        };
        auto a = key(idx[t + e]), b = key(idx[t + (e + 1) % 3]);
        if (b < a) std::swap(a, b);
        ++uses[{a, b}];
      }
    for (const auto& [edge, count] : uses) {
      if (count != 1) continue;
      const auto [x0, y0, z0] = edge.first;
      const auto [x1, y1, z1] = edge.second;
      const bool border =
          (x0 == x1 && (x0 == 10 || x0 == 50)) || (z0 == z1 && (z0 == -20 || z0 == 20));
      EXPECT_TRUE(border) << "interior boundary edge at " << x0 << " " << z0;
    }
    triangles[mode == Refine::adaptive ? 0 : 1] = r.triangles_out;
  }
  EXPECT_LT(double(triangles[0]), 0.4 * double(triangles[1]));
}

// The refiner measures the positions the file will hold: every new position is a float32 value
// (GCC 12.2 at -O2 once vectorized the rounding away for x and y, so the refiner measured points
// the file never held and certification failed on far floors by 1e-4 of the tolerance). Cuts at
// fractions like 4/9 (an edge cut into 9 pieces) give doubles that are not floats.
TEST(ConvertExact, RefinedPositionsAreFloatsAndMeetTheToleranceAsStored) {
  auto is_float = [](const Vec3& v) {
    return double(float(v.x)) == v.x && double(float(v.y)) == v.y && double(float(v.z)) == v.z;
  };
  const Vec3 blended =
      blend_position({15, -1, 15}, {20, -1, 20}, {15, -1, 15}, double(float(4.0 / 9.0)), 0.0);
  EXPECT_TRUE(is_float(blended)) << blended.x << " " << blended.y << " " << blended.z;
  const MeshSpec m = grid({46, -1, 0}, 4, 2);
  const std::vector<Vec3> positions = positions_of(m);
  const Patch patch{positions, m.indices};
  for (const Refine mode : {Refine::adaptive, Refine::compact, Refine::uniform}) {
    SCOPED_TRACE(std::string(refine_name(mode)));
    const RefineParams p = refine_params(Geometry::hyperbolic, 0.001, 1'000'000);
    const RefineResult r = refine_triangles({&patch, 1}, p, mode);
    const RefinedPatch& out = r.patches[0];
    ASSERT_GT(out.new_positions.size(), 1000u);
    std::size_t not_float = 0;
    for (const Vec3& v : out.new_positions) not_float += !is_float(v);
    EXPECT_EQ(not_float, 0u) << "of " << out.new_positions.size() << " new positions";
    if (mode != Refine::uniform) {
      EXPECT_LE(worst_deviation(p, positions, out) * p.radius, p.tolerance * (1 + 1e-9));
    }
  }
}

// Compact refinement takes out vertices inside input triangles: fewer triangles than adaptive,
// in both curved geometries (a far floor in hyperbolic space, a floor within the injective
// radius in elliptic space), every triangle still within the tolerance (recomputed by the
// check), the input edges cut as adaptive cuts them (the same boundary edges), the attributes of
// every vertex still the linear blend of its input triangle's (UV is linear in position on this
// floor), and the same output twice.
TEST(ConvertExact, CompactTakesOutInnerVerticesAndKeepsTheInvariants) {
  struct Case {
    Geometry g;
    Vec3 center;
    double size, tolerance;
  };
  for (const Case& k : {Case{Geometry::hyperbolic, {30, -1, 0}, 40, 0.02},
                        Case{Geometry::elliptic, {8, -1, 0}, 8, 0.002}}) {
    SCOPED_TRACE(std::string(geometry_name(k.g)));
    std::size_t triangles[3], border[3];
    std::vector<std::vector<std::uint8_t>> bytes[3];
    const Refine modes[3] = {Refine::adaptive, Refine::compact, Refine::compact};
    for (int run = 0; run < 3; ++run) {
      Scene s = empty_scene();
      add_node(s, add_mesh(s, grid(k.center, k.size, 2)));
      ConvertOptions o;
      o.geometry = k.g;
      o.radius = 10;
      o.tolerance = k.tolerance;
      o.refine = modes[run];
      const ConvertReport r = convert_scene(s, o);
      ASSERT_TRUE(r.max_deviation);
      EXPECT_LE(*r.max_deviation, k.tolerance * (1 + 1e-9));
      const CheckResult c = check_converted(s, k.tolerance);
      for (const auto& f : c.failures) ADD_FAILURE() << f;
      triangles[run] = r.triangles_out;
      border[run] = boundary_edges(s, 0);
      const auto& prim = s.document.meshes[0].primitives[0];
      const AccessorData& pos = s.accessor(prim.attributes.at("POSITION"));
      const AccessorData& uv = s.accessor(prim.attributes.at("TEXCOORD_0"));
      double worst = 0;
      for (std::size_t i = 0; i < pos.count; ++i) {
        const double u = (pos.get(i, 0) - k.center.x) / k.size + 0.5;
        const double v = (pos.get(i, 2) - k.center.z) / k.size + 0.5;
        worst = std::max({worst, std::abs(uv.get(i, 0) - u), std::abs(uv.get(i, 1) - v)});
      }
      EXPECT_LT(worst, 1e-5) << refine_name(modes[run]);
      for (const auto& d : s.data) bytes[run].push_back(d.bytes);
    }
    EXPECT_GT(triangles[0], 100u);
    EXPECT_LT(triangles[1], triangles[0]);
    EXPECT_EQ(border[1], border[0]);
    EXPECT_EQ(triangles[2], triangles[1]);
    EXPECT_TRUE(bytes[2] == bytes[1]) << "a second compact run differs";
  }
}

// Compact mode at the refine level, on far floors in both curved geometries: it removes
// vertices and merges others into a moved neighbour (both happen), and every vertex it keeps
// inside an input triangle, moved or not, lies in that triangle with barycentric weights that
// give back its position; every triangle within the tolerance; fewer triangles than adaptive;
// no input edge cut differently (the same vertices on input edges).
TEST(ConvertExact, CompactRemovesAndMergesVerticesInsideTheirTriangles) {
  const MeshSpec m = grid({30, -1, 0}, 40, 2);
  const std::vector<Vec3> positions = positions_of(m);
  const Patch patch{positions, m.indices};
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic}) {
    SCOPED_TRACE(std::string(geometry_name(g)));
    const RefineParams p = refine_params(g, 0.005, 1'000'000);
    const RefineResult adaptive = refine_triangles({&patch, 1}, p, Refine::adaptive);
    const RefineResult compact = refine_triangles({&patch, 1}, p, Refine::compact);
    EXPECT_EQ(adaptive.removed_vertices + adaptive.merged_vertices, 0u);
    EXPECT_GT(compact.removed_vertices, 0u);
    EXPECT_GT(compact.merged_vertices, 0u);
    const RefinedPatch& out = compact.patches[0];
    EXPECT_LT(out.indices.size(), adaptive.patches[0].indices.size());
    EXPECT_LE(worst_deviation(p, positions, out) * p.radius, p.tolerance * (1 + 1e-6));
    std::size_t inside = 0;
    std::set<std::tuple<double, double, double>> on_edges[2];
    for (int mode = 0; mode < 2; ++mode) {
      const RefinedPatch& o = mode == 0 ? adaptive.patches[0] : out;
      for (std::size_t k = 0; k < o.new_vertices.size(); ++k) {
        const VertexRecipe& r = o.new_vertices[k];
        const Vec3 q = o.new_positions[k];
        if (r.parent[2] == r.parent[0]) {  // on an edge: w1 along it
          on_edges[mode].insert({q.x, q.y, q.z});
          continue;
        }
        if (mode == 0) continue;
        ++inside;
        const double w0 = 1 - r.w1 - r.w2;
        EXPECT_GT(std::min({w0, r.w1, r.w2}), 0) << "vertex " << k << " outside its triangle";
        const Vec3 b = positions[r.parent[0]] * w0 + positions[r.parent[1]] * r.w1 +
                       positions[r.parent[2]] * r.w2;
        EXPECT_LT(length(b - q), 1e-5) << "vertex " << k;
      }
    }
    EXPECT_GT(inside, 0u);
    EXPECT_TRUE(on_edges[0] == on_edges[1]) << "input edges cut differently";
  }
}

// A floor cell far beyond the injective radius in elliptic space (3.4 to 4 curved units out):
// the exponential map bends its diagonal in an S, so the diagonal's midpoint lies on the
// geodesic while its pieces do not. Refinement cut the faces along it at their short edges for
// ever (more than 200,000 triangles, then the error) until slivers were cut at their longest
// edge; now it ends, small and within the tolerance.
TEST(ConvertExact, SliversAlongAnSBentEdgeAreCutAtTheirLongestEdge) {
  const MeshSpec m = grid({32.5, -1, 17.5}, 5, 1);
  const std::vector<Vec3> positions = positions_of(m);
  const Patch patch{positions, m.indices};
  for (const Refine mode : {Refine::adaptive, Refine::compact}) {
    const RefineParams p = refine_params(Geometry::elliptic, 0.002, 200'000);
    const RefineResult r = refine_triangles({&patch, 1}, p, mode);
    const RefinedPatch& out = r.patches[0];
    EXPECT_LT(out.indices.size() / 3, 1000u) << refine_name(mode);
    EXPECT_LE(worst_deviation(p, positions, out) * p.radius, p.tolerance * (1 + 1e-6))
        << refine_name(mode);
  }
}

// A closed cube (24 vertices: seams in normals and UVs) stays closed by position, and the new
// vertices on a face take that face's normal (interpolated, renormalized).
TEST(ConvertExact, ClosedCubeStaysClosedAcrossSeams) {
  for (const Refine mode : {Refine::adaptive, Refine::compact})
    for (const Placement placement : {Placement::object, Placement::world}) {
      SCOPED_TRACE(std::string(refine_name(mode)));
      Scene s = empty_scene();
      add_node(s, add_mesh(s, cube({0, 0, 0}, 4)), {8, 0, 0});
      EXPECT_EQ(boundary_edges(s, 0), 0u);
      ConvertOptions o;
      o.radius = 5;
      o.tolerance = 0.002;
      o.placement = placement;
      o.refine = mode;
      const ConvertReport r = convert_scene(s, o);
      EXPECT_GT(r.triangles_out, r.triangles_in);
      EXPECT_EQ(boundary_edges(s, 0), 0u);
      const CheckResult c = check_converted(s, 0.002);
      for (const auto& f : c.failures) ADD_FAILURE() << f;
      const auto& prim = s.document.meshes[0].primitives[0];
      const AccessorData& pos = s.accessor(prim.attributes.at("POSITION"));
      const AccessorData& nrm = s.accessor(prim.attributes.at("NORMAL"));
      const AccessorData& uv = s.accessor(prim.attributes.at("TEXCOORD_0"));
      for (std::size_t i = 24; i < pos.count; ++i) {
        const Vec3 n{nrm.get(i, 0), nrm.get(i, 1), nrm.get(i, 2)};
        EXPECT_NEAR(length(n), 1, 1e-6);
        EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1, 1e-6);
        EXPECT_GE(uv.get(i, 0), 0);
        EXPECT_LE(uv.get(i, 0), 1);
      }
    }
}

// Non-manifold input: a fin of three triangles on one edge, a duplicated face, a reversed copy,
// a degenerate (repeated vertex) face. Nothing aborts, no face is dropped, the tolerance holds.
TEST(ConvertExact, NonManifoldAndDegenerateFacesAreKept) {
  MeshSpec m;
  m.positions = {30, 0, -10, 30, 0, 10, 45, 0, 0, 20, 10, 0, 20, -10, 0, 40, 5, 5};
  m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4,  // three faces on edge 0-1
               0, 1, 2,                    // a duplicate
               1, 0, 2,                    // reversed
               0, 0, 5,                    // degenerate: a repeated vertex
               2, 5, 5};
  auto area_and_degenerate = [](const Scene& scene) {
    const auto& prim = scene.document.meshes[0].primitives[0];
    const AccessorData& pos = scene.accessor(prim.attributes.at("POSITION"));
    const auto idx = scene.accessor(prim.indices).to_indices();
    double area = 0;
    std::size_t degenerate = 0;
    for (std::size_t t = 0; t < idx.size(); t += 3) {
      Vec3 p[3];
      for (int k = 0; k < 3; ++k)
        p[k] = {pos.get(idx[t + k], 0), pos.get(idx[t + k], 1), pos.get(idx[t + k], 2)};
      area += 0.5 * length(cross(p[1] - p[0], p[2] - p[0]));
      degenerate += p[0] == p[1] || p[1] == p[2] || p[0] == p[2];
    }
    return std::make_pair(area, degenerate);
  };
  for (const Refine mode : {Refine::adaptive, Refine::compact}) {
    SCOPED_TRACE(std::string(refine_name(mode)));
    Scene s = empty_scene();
    add_node(s, add_mesh(s, m));
    ConvertOptions o;
    o.radius = 10;
    o.tolerance = 0.05;
    o.refine = mode;
    const auto [area_in, degenerate_in] = area_and_degenerate(s);
    const ConvertReport r = convert_scene(s, o);
    EXPECT_GT(r.triangles_out, 7u * 10);
    const CheckResult c = check_converted(s, 0.05);
    for (const auto& f : c.failures) ADD_FAILURE() << f;
    // The area is kept: no face was dropped; the degenerate faces are still there.
    const auto [area_out, degenerate_out] = area_and_degenerate(s);
    EXPECT_NEAR(area_out, area_in, 1e-6 * area_in);
    EXPECT_EQ(degenerate_in, 2u);
    EXPECT_GE(degenerate_out, degenerate_in);
  }
}

// The same mesh through the shared-edge path, copies included (follow_duplicates off): every
// edge is then shared by several faces. This ran away (millions of triangles: faces cut again and
// again at a short edge by their neighbours' choices, slivers converging onto a long edge) until
// a face across a split edge was first cut at its own longest failing edge.
TEST(ConvertExact, SharedEdgePathWithCopiesStaysBounded) {
  const std::vector<Vec3> positions = {{30, 0, -10}, {30, 0, 10},  {45, 0, 0},
                                       {20, 10, 0},  {20, -10, 0}, {40, 5, 5}};
  const std::vector<std::uint32_t> indices = {0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 1,
                                              2, 1, 0, 2, 0, 0, 5, 2, 5, 5};
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic})
    for (const double tolerance : {0.05, 0.01}) {
      RefineParams p = refine_params(g, tolerance, 200'000);
      p.follow_duplicates = false;
      const Patch patch{positions, indices};
      const RefineResult r = refine_triangles({&patch, 1}, p, Refine::adaptive);
      EXPECT_EQ(r.duplicate_faces, 2u);
      const RefinedPatch& out = r.patches[0];
      EXPECT_LE(worst_deviation(p, positions, out) * p.radius, tolerance * (1 + 1e-6)) << tolerance;
      EXPECT_GT(out.indices.size() / 3, 7u * 10);
    }
}

// Double-sided geometry (every triangle also reversed) and duplicated triangles refine through
// the shared-edge path: bounded (close to twice the single-sided count), within the tolerance,
// at several tolerances and in both curved geometries.
TEST(ConvertExact, DoubleSidedAndDuplicatedTrianglesRefineBounded) {
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic})
    for (const double tolerance : {0.05, 0.01, 0.002}) {
      ConvertOptions o;
      o.geometry = g;
      o.radius = 10;
      o.tolerance = tolerance;
      Scene single = empty_scene();
      add_node(single, add_mesh(single, grid({30, 0, 5}, 20, 3)));
      const std::size_t single_out = convert_scene(single, o).triangles_out;
      for (const bool reversed : {true, false}) {
        MeshSpec m = grid({30, 0, 5}, 20, 3);
        const std::size_t n = m.indices.size();
        for (std::size_t t = 0; t < n; t += 3)
          m.indices.insert(m.indices.end(), {m.indices[t], m.indices[t + (reversed ? 2 : 1)],
                                             m.indices[t + (reversed ? 1 : 2)]});
        Scene s = empty_scene();
        add_node(s, add_mesh(s, m));
        o.max_triangles = 20 * single_out;  // a runaway stops here with an error
        const ConvertReport r = convert_scene(s, o);
        EXPECT_LE(r.triangles_out, 3 * single_out) << tolerance << " reversed " << reversed;
        EXPECT_GE(r.triangles_out, 2 * single_out / 3) << tolerance << " reversed " << reversed;
        const CheckResult c = check_converted(s, tolerance);
        for (const auto& f : c.failures) ADD_FAILURE() << f;
      }
    }
}

TEST(ConvertExact, LinesAreRefinedAndKeepTheirMode) {
  for (const int mode : {TINYGLTF_MODE_LINE, TINYGLTF_MODE_LINE_STRIP, TINYGLTF_MODE_LINE_LOOP}) {
    MeshSpec m;
    m.positions = {30, 0, -20, 30, 0, 20, 50, 0, 0};
    m.mode = mode;
    if (mode == TINYGLTF_MODE_LINE) m.indices = {0, 1, 1, 2};
    Scene s = empty_scene();
    add_node(s, add_mesh(s, m));
    ConvertOptions o;
    o.radius = 10;
    o.tolerance = 0.01;
    const ConvertReport r = convert_scene(s, o);
    EXPECT_EQ(s.document.meshes[0].primitives[0].mode, mode);
    EXPECT_GT(r.segments_out, 10 * r.segments_in) << mode;
    const CheckResult c = check_converted(s, 0.01);
    for (const auto& f : c.failures) ADD_FAILURE() << f;
    EXPECT_GT(c.max_deviation, 0.001);
  }
}

TEST(ConvertExact, JointsAndWeightsAreMergedAtNewVertices) {
  Scene s = empty_scene();
  const int mesh = add_mesh(s, grid({30, 0, 0}, 20, 1));
  auto& prim = s.document.meshes[mesh].primitives[0];
  // Vertex 0..3: joints {i, 4} with weights {0.75, 0.25}.
  const std::vector<std::uint8_t> joints = {0, 4, 0, 0, 1, 4, 0, 0, 2, 4, 0, 0, 3, 4, 0, 0};
  AccessorData j;
  j.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  j.type = TINYGLTF_TYPE_VEC4;
  j.count = 4;
  j.bytes = joints;
  prim.attributes["JOINTS_0"] = s.add_accessor(j);
  prim.attributes["WEIGHTS_0"] = s.add_accessor(AccessorData::from_floats(
      TINYGLTF_TYPE_VEC4,
      std::vector<float>{.75f, .25f, 0, 0, .75f, .25f, 0, 0, .75f, .25f, 0, 0, .75f, .25f, 0, 0}));
  tinygltf::Skin skin;
  for (int k = 0; k < 5; ++k) skin.joints.push_back(add_node(s, -1));
  s.document.skins.push_back(skin);
  const int node = add_node(s, mesh);
  s.document.nodes[node].skin = 0;
  ConvertOptions o;
  o.radius = 10;
  o.tolerance = 0.05;
  std::vector<std::string> warnings;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  convert_scene(s, o);
  const auto& out = s.document.meshes[mesh].primitives[0];
  const AccessorData& jw = s.accessor(out.attributes.at("JOINTS_0"));
  const AccessorData& ww = s.accessor(out.attributes.at("WEIGHTS_0"));
  ASSERT_GT(jw.count, 4u);
  for (std::size_t i = 0; i < jw.count; ++i) {
    double sum = 0;
    bool has4 = false;
    for (int c = 0; c < 4; ++c) {
      sum += ww.get(i, c);
      if (jw.get(i, c) == 4 && ww.get(i, c) > 0) {
        has4 = true;
        EXPECT_NEAR(ww.get(i, c), 0.25, 1e-6);  // every parent gives joint 4 a quarter
      }
    }
    EXPECT_NEAR(sum, 1, 1e-6);
    EXPECT_TRUE(has4);
  }
  // The skin is curved (docs/format.md, section 8.1), without a warning.
  EXPECT_TRUE(curved_space::skin_inverse_bind_matrices(s.document.skins[0], "skins[0]"));
  for (const auto& w : warnings) EXPECT_EQ(w.find("skins[0]"), std::string::npos) << w;
}

TEST(ConvertExact, MaxTrianglesStopsWithAClearError) {
  Scene s = empty_scene();
  add_node(s, add_mesh(s, grid({30, 0, 0}, 40, 1)));
  ConvertOptions o;
  o.radius = 10;
  o.tolerance = 1e-4;
  o.max_triangles = 1000;
  try {
    convert_scene(s, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::budget) << e.what();
    EXPECT_EQ(e.limit(), Limit::triangles) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than 1000 triangles, the triangle limit"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos)
        << "the library names no flag: " << e.what();
  }
}

// --max-edge: every output edge is at most that long (geodesic, source units), also in flat
// space where the deviation is always zero.
TEST(ConvertExact, MaxEdgeBoundsEveryEdge) {
  for (const Geometry g : {Geometry::hyperbolic, Geometry::euclidean, Geometry::spherical}) {
    Scene s = empty_scene();
    add_node(s, add_mesh(s, grid({3, 0, 0}, 8, 2)));
    ConvertOptions o;
    o.geometry = g;
    o.radius = 10;
    o.max_edge = 0.7;
    o.tolerance = 1;  // the deviation alone would not split anything
    const ConvertReport r = convert_scene(s, o);
    EXPECT_GT(r.triangles_out, 8u * 20) << geometry_name(g);
    const auto& prim = s.document.meshes[0].primitives[0];
    const AccessorData& p4 = s.accessor(prim.attributes.at("_POSITION4D"));
    const auto idx = s.accessor(prim.indices).to_indices();
    double longest = 0;
    for (std::size_t t = 0; t < idx.size(); t += 3)
      for (int e = 0; e < 3; ++e) {
        auto point = [&](std::uint32_t v) {
          return project_to_geometry(g, {p4.get(v, 0), p4.get(v, 1), p4.get(v, 2), p4.get(v, 3)});
        };
        longest =
            std::max(longest, distance(g, point(idx[t + e]), point(idx[t + (e + 1) % 3])) * 10);
      }
    EXPECT_LE(longest, 0.7 * (1 + 1e-5)) << geometry_name(g);
    EXPECT_GT(longest, 0.3) << geometry_name(g);
  }
}

}  // namespace
}  // namespace curvify::test
