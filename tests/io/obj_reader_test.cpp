// OBJ reader (the MTL side: obj_mtl_test.cpp): small fixtures written by the tests, with
// ground truth worked out by hand.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "obj_test_support.h"

namespace curvify::test {
namespace {

TEST(ObjReader, TriangleGivesOneNodeMeshAndPrimitive) {
  TempFolder folder;
  const auto file = folder.write("triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Loaded loaded = load(file);
  const Scene& scene = loaded.scene;
  EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
  check_scene(scene, "triangle.obj");

  EXPECT_EQ(scene.document.asset.version, "2.0");
  EXPECT_EQ(scene.document.asset.generator, "curvify");
  ASSERT_EQ(scene.document.scenes.size(), 1u);
  EXPECT_EQ(scene.document.defaultScene, 0);
  EXPECT_EQ(scene.document.scenes[0].nodes, std::vector<int>{0});
  ASSERT_EQ(scene.document.nodes.size(), 1u);
  EXPECT_EQ(scene.document.nodes[0].mesh, 0);
  EXPECT_EQ(scene.document.nodes[0].name, "triangle");  // no o/g: named after the file
  EXPECT_TRUE(scene.document.buffers.empty());
  EXPECT_TRUE(scene.document.bufferViews.empty());

  const tinygltf::Primitive& primitive = only_primitive(scene);
  EXPECT_EQ(primitive.mode, TINYGLTF_MODE_TRIANGLES);
  EXPECT_EQ(primitive.material, -1);
  EXPECT_EQ(primitive.attributes.size(), 1u);  // POSITION only: no normals are made up
  EXPECT_EQ(attribute(scene, primitive, "POSITION"),
            (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  EXPECT_EQ(indices(scene, primitive), (std::vector<std::uint32_t>{0, 1, 2}));
  for (const tinygltf::Accessor& accessor : scene.document.accessors) {
    EXPECT_EQ(accessor.bufferView, -1);
  }
}

TEST(ObjReader, ConvexQuadIsTwoTrianglesOfItsArea) {
  TempFolder folder;
  const auto file = folder.write("quad.obj", "v 0 0 0\nv 2 0 0\nv 2 3 0\nv 0 3 0\nf 1 2 3 4\n");
  const Loaded loaded = load(file);
  const tinygltf::Primitive& primitive = only_primitive(loaded.scene);
  EXPECT_EQ(indices(loaded.scene, primitive).size(), 6u);
  EXPECT_EQ(attribute(loaded.scene, primitive, "POSITION").size(), 12u);
  const Vec3 area = vector_area_sum(loaded.scene, primitive);
  EXPECT_DOUBLE_EQ(area[2], 12.0);  // twice the area, facing +z like the quad
  EXPECT_DOUBLE_EQ(area[0], 0.0);
  EXPECT_DOUBLE_EQ(area[1], 0.0);
}

// A comb: concave, 12 corners, area 3*1 + teeth of 0.5, 1 and 0.5 = 5, in a tilted plane.
std::vector<std::array<double, 2>> comb() {
  return {{0, 0}, {3, 0}, {3, 2}, {2.5, 2}, {2.5, 1}, {2, 1},
          {2, 2}, {1, 2}, {1, 1}, {0.5, 1}, {0.5, 2}, {0, 2}};
}

bool inside_polygon(const std::vector<std::array<double, 2>>& polygon, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) {
      inside = !inside;
    }
  }
  return inside;
}

TEST(ObjReader, ConcavePolygonKeepsItsAreaAndStaysInside) {
  TempFolder folder;
  const auto polygon = comb();
  // The plane z = 0.5 x (tilted), so the reader must project.
  std::ostringstream obj;
  for (const auto& [x, y] : polygon) obj << "v " << x << " " << y << " " << 0.5 * x << "\n";
  obj << "f";
  for (std::size_t i = 1; i <= polygon.size(); ++i) obj << " " << i;
  obj << "\n";
  const Loaded loaded = load(folder.write("comb.obj", obj.str()));
  EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
  const tinygltf::Primitive& primitive = only_primitive(loaded.scene);
  const std::vector<double> p = attribute(loaded.scene, primitive, "POSITION");
  const std::vector<std::uint32_t> idx = indices(loaded.scene, primitive);
  ASSERT_EQ(idx.size(), 3 * (polygon.size() - 2));  // no triangle lost

  const Vec3 normal = newell([&] {
    std::vector<Vec3> corners;
    for (const auto& [x, y] : polygon) corners.push_back({x, y, 0.5 * x});
    return corners;
  }());
  double area = 0;
  for (std::size_t t = 0; t < idx.size(); t += 3) {
    const Vec3 a = position(p, idx[t]), b = position(p, idx[t + 1]), c = position(p, idx[t + 2]);
    const Vec3 n = cross(sub(b, a), sub(c, a));
    EXPECT_GT(dot(n, normal), 0) << "triangle " << t / 3 << " is flipped or flat";
    area += 0.5 * norm(n);
    // Every triangle inside the polygon: its centroid, in the polygon's (x, y) parameters.
    const double cx = (a[0] + b[0] + c[0]) / 3, cy = (a[1] + b[1] + c[1]) / 3;
    EXPECT_TRUE(inside_polygon(polygon, cx, cy)) << "triangle " << t / 3 << " is outside";
  }
  const double expected = 5 * std::sqrt(1.25);  // tilt stretches x by sqrt(1 + 0.5^2)
  EXPECT_NEAR(area, expected, 1e-6);
}

TEST(ObjReader, NonPlanarPolygonKeepsItsVectorArea) {
  TempFolder folder;
  // A hexagon whose corners go up and down by 0.3: not planar, concave in projection.
  std::ostringstream obj;
  std::vector<Vec3> corners;
  for (int i = 0; i < 6; ++i) {
    const double angle = 2 * std::numbers::pi * i / 6;
    const double radius = i == 2 ? 0.3 : 1.0;  // one corner pulled in: concave
    corners.push_back({radius * std::cos(angle), radius * std::sin(angle), i % 2 ? 0.3 : -0.3});
  }
  for (const Vec3& c : corners) obj << "v " << c[0] << " " << c[1] << " " << c[2] << "\n";
  obj << "f 1 2 3 4 5 6\n";
  const Loaded loaded = load(folder.write("saddle.obj", obj.str()));
  const tinygltf::Primitive& primitive = only_primitive(loaded.scene);
  EXPECT_EQ(indices(loaded.scene, primitive).size(), 12u);
  const Vec3 expected = newell(corners);
  const Vec3 got = vector_area_sum(loaded.scene, primitive);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], expected[k], 1e-5);
}

TEST(ObjReader, NegativeIndicesCountFromTheEnd) {
  TempFolder folder;
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  const Loaded relative = load(folder.write("relative.obj", vertices + "f -4 -3 -2 -1\n"));
  const Loaded absolute = load(folder.write("absolute.obj", vertices + "f 1 2 3 4\n"));
  const auto& a = only_primitive(relative.scene);
  const auto& b = only_primitive(absolute.scene);
  EXPECT_EQ(attribute(relative.scene, a, "POSITION"), attribute(absolute.scene, b, "POSITION"));
  EXPECT_EQ(indices(relative.scene, a), indices(absolute.scene, b));

  // Relative to the vertices read so far, not to the file's total.
  const Loaded later = load(folder.write(
      "later.obj",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 -2 -1\n"));
  const auto& c = only_primitive(later.scene);
  EXPECT_EQ(attribute(later.scene, c, "POSITION").size(), 18u);
  EXPECT_EQ(attribute(later.scene, c, "POSITION")[9], 5.0);
}

TEST(ObjReader, AllCornerFormsAndFlippedTextureCoordinates) {
  TempFolder folder;
  const auto file = folder.write("forms.obj",
                                 "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                 "vt 0.25 0.125\nvt 1 0\nvt 0 1\n"
                                 "vn 0 0 1\nvn 0 0 2\n"  // the second is not unit length
                                 "o positions\nf 1 2 3\n"
                                 "o with_uv\nf 1/1 2/2 3/3\n"
                                 "o with_normal\nf 1//1 2//1 3//2\n"
                                 "o with_both\nf 1/1/1 2/2/1 3/3/1\n");
  const Loaded loaded = load(file);
  EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
  const auto& meshes = loaded.scene.document.meshes;
  ASSERT_EQ(meshes.size(), 4u);
  EXPECT_EQ(meshes[0].name, "positions");
  const auto& positions = meshes[0].primitives.at(0);
  const auto& with_uv = meshes[1].primitives.at(0);
  const auto& with_normal = meshes[2].primitives.at(0);
  const auto& with_both = meshes[3].primitives.at(0);
  EXPECT_EQ(positions.attributes.size(), 1u);
  EXPECT_EQ(with_uv.attributes.count("TEXCOORD_0"), 1u);
  EXPECT_EQ(with_uv.attributes.count("NORMAL"), 0u);
  EXPECT_EQ(with_normal.attributes.count("NORMAL"), 1u);
  EXPECT_EQ(with_normal.attributes.count("TEXCOORD_0"), 0u);
  EXPECT_EQ(with_both.attributes.size(), 3u);
  // t_gltf = 1 - t_obj
  EXPECT_EQ(attribute(loaded.scene, with_uv, "TEXCOORD_0"),
            (std::vector<double>{0.25, 0.875, 1, 1, 0, 0}));
  // Normals come out unit length.
  EXPECT_EQ(attribute(loaded.scene, with_normal, "NORMAL"),
            (std::vector<double>{0, 0, 1, 0, 0, 1, 0, 0, 1}));
}

TEST(ObjReader, VerticesAreDeduplicatedOnTheWholeTriple) {
  TempFolder folder;
  // Two quads sharing an edge; the shared positions have different texture coordinates in
  // the second quad, so only two of them are shared: 4 + 2 (same triple) ... see below.
  const auto file = folder.write("dedup.obj",
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                 "f 1/1 2/2 3/3 4/4\n"
                                 "f 2/2 5/1 6/4 3/3\n"  // shares (2/2) and (3/3)
                                 "f 2/1 5/2 6/3\n");    // 2/1 is a new triple
  const Loaded loaded = load(file);
  const auto& primitive = only_primitive(loaded.scene);
  EXPECT_EQ(attribute(loaded.scene, primitive, "POSITION").size() / 3, 4u + 2u + 2u + 1u);
  EXPECT_EQ(indices(loaded.scene, primitive).size(), 3u * 5);
}

TEST(ObjReader, MissingTextureCoordinatesAreFilledWithZeroAndWarnedOnce) {
  TempFolder folder;
  const auto file = folder.write("mixed.obj",
                                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\n"
                                 "f 1/1 2/1 3/1\nf 2 4 3\nf 4 3 2\n");
  const Loaded loaded = load(file);
  const auto& primitive = only_primitive(loaded.scene);
  EXPECT_EQ(indices(loaded.scene, primitive).size(), 9u);  // no face dropped
  const std::vector<double> uv = attribute(loaded.scene, primitive, "TEXCOORD_0");
  ASSERT_EQ(uv.size(), 2u * 6);
  EXPECT_EQ(uv[0], 0.5);
  EXPECT_EQ(uv[6], 0.0);  // vertex 3: (2, no vt)
  ASSERT_EQ(loaded.warnings.size(), 1u) << all_warnings(loaded);
  EXPECT_NE(loaded.warnings[0].find("3 vertices have no texture coordinate"), std::string::npos)
      << loaded.warnings[0];
}

TEST(ObjReader, GroupsBecomeNamedNodesAndMaterialsBecomePrimitives) {
  TempFolder folder;
  folder.write("colours.mtl", "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n");
  const auto file = folder.write("groups.obj",
                                 "mtllib colours.mtl\n"
                                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                 "f 1 2 3\n"  // default group
                                 "g front  cube\nusemtl red\nf 1 2 3\n"
                                 "usemtl green\nf 2 4 3\n"
                                 "usemtl red\nf 3 2 4\n"    // back to red: same primitive
                                 "o lamp\nf 1 2 4\n"        // o: new mesh, material stays
                                 "g front cube\nf 4 3 1\n"  // front cube again: same mesh
                                 "g default\nf 1 3 4\n");   // g default under o lamp
  const Loaded loaded = load(file);
  EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
  const auto& document = loaded.scene.document;
  check_scene(loaded.scene, "groups.obj");
  ASSERT_EQ(document.materials.size(), 2u);
  EXPECT_EQ(document.materials[0].name, "red");
  EXPECT_EQ(document.materials[1].name, "green");
  ASSERT_EQ(document.meshes.size(), 4u);
  EXPECT_EQ(document.meshes[0].name, "groups");
  EXPECT_EQ(document.meshes[1].name, "front cube");
  EXPECT_EQ(document.meshes[2].name, "lamp");
  EXPECT_EQ(document.meshes[3].name, "front cube");  // o lamp / g front cube
  ASSERT_EQ(document.nodes.size(), 4u);
  EXPECT_EQ(document.scenes[0].nodes, (std::vector<int>{0, 1, 2, 3}));
  for (std::size_t i = 0; i < document.nodes.size(); ++i) {
    EXPECT_EQ(document.nodes[i].mesh, int(i));
    EXPECT_EQ(document.nodes[i].name, document.meshes[i].name);
  }
  const auto& front = document.meshes[1];
  ASSERT_EQ(front.primitives.size(), 2u);
  EXPECT_EQ(front.primitives[0].material, 0);
  EXPECT_EQ(front.primitives[1].material, 1);
  EXPECT_EQ(indices(loaded.scene, front.primitives[0]).size(), 6u);
  const auto& lamp = document.meshes[2];
  ASSERT_EQ(lamp.primitives.size(), 1u);
  EXPECT_EQ(lamp.primitives[0].material, 0);
  EXPECT_EQ(indices(loaded.scene, lamp.primitives[0]).size(), 6u);  // with its g default face
}

TEST(ObjReader, LinesAndPoints) {
  TempFolder folder;
  const auto file = folder.write("wire.obj",
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\n"
                                 "l 1 2 3 4 1\np 1 3\np 4\nf 1 2 3\n");
  const Loaded loaded = load(file);
  EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
  const auto& primitives = loaded.scene.document.meshes.at(0).primitives;
  ASSERT_EQ(primitives.size(), 3u);
  EXPECT_EQ(primitives[0].mode, TINYGLTF_MODE_LINE);
  EXPECT_EQ(indices(loaded.scene, primitives[0]),
            (std::vector<std::uint32_t>{0, 1, 1, 2, 2, 3, 3, 0}));
  EXPECT_EQ(primitives[1].mode, TINYGLTF_MODE_POINTS);
  EXPECT_EQ(indices(loaded.scene, primitives[1]), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(attribute(loaded.scene, primitives[1], "POSITION"),
            (std::vector<double>{0, 0, 0, 1, 1, 0, 0, 1, 0}));
  EXPECT_EQ(primitives[2].mode, TINYGLTF_MODE_TRIANGLES);
}

TEST(ObjReader, VertexColours) {
  TempFolder folder;
  const auto file = folder.write("colour.obj",
                                 "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 5 5 5\n"
                                 "f 1 2 3\ng plain\nf 4 1 2\n");
  const Loaded loaded = load(file);
  const auto& meshes = loaded.scene.document.meshes;
  ASSERT_EQ(meshes.size(), 2u);
  EXPECT_EQ(attribute(loaded.scene, meshes[0].primitives[0], "COLOR_0"),
            (std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  // Uncoloured vertices are white.
  EXPECT_EQ(attribute(loaded.scene, meshes[1].primitives[0], "COLOR_0"),
            (std::vector<double>{1, 1, 1, 1, 0, 0, 0, 1, 0}));
}

TEST(ObjReader, OutOfRangeIndicesAreErrorsNamingFileAndLine) {
  TempFolder folder;
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(read_error(folder.write("chair.obj", vertices + "f 1 2 9\n")),
            "chair.obj: line 4: face index 9 out of range (3 vertices)");
  EXPECT_EQ(read_error(folder.write("neg.obj", vertices + "# c\nf -1 -2 -4\n")),
            "neg.obj: line 5: face index -4 out of range (3 vertices)");
  EXPECT_EQ(read_error(folder.write("zero.obj", vertices + "f 0 1 2\n")),
            "zero.obj: line 4: face index 0 out of range (3 vertices)");
  EXPECT_EQ(read_error(folder.write("vt.obj", vertices + "vt 0 0\nf 1/1 2/2 3/1\n")),
            "vt.obj: line 5: face texture coordinate index 2 out of range (1 texture coordinates)");
  EXPECT_EQ(read_error(folder.write("vn.obj", vertices + "f 1//1 2//1 3//1\n")),
            "vn.obj: line 4: face normal index 1 out of range (0 normals)");
  EXPECT_EQ(read_error(folder.write("line.obj", vertices + "l 1 4\n")),
            "line.obj: line 4: line index 4 out of range (3 vertices)");
  // Forward references are out of range too: indices count the vertices read so far.
  EXPECT_EQ(read_error(folder.write("forward.obj", "f 1 2 3\n" + vertices)),
            "forward.obj: line 1: face index 1 out of range (0 vertices)");
}

TEST(ObjReader, ErrorsCarryKindAndPlaceAsFields) {
  TempFolder folder;
  const fs::path bad = folder.write("chair.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  try {
    read_scene(bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_EQ(e.limit(), Limit::none);
    EXPECT_EQ(fs::path(e.place().file).filename(), "chair.obj");
    EXPECT_EQ(e.place().where, "line 4");
    EXPECT_EQ(e.detail(), "face index 9 out of range (3 vertices)");
  }
  try {
    read_scene(folder.path() / "missing.obj");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::io) << e.what();
    EXPECT_EQ(e.detail(), "file not found") << e.what();
  }
  ReadOptions small;
  small.max_bytes = 16;
  try {
    read_scene(bad, small);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::budget) << e.what();
    EXPECT_EQ(e.limit(), Limit::bytes) << e.what();
  }
}

TEST(ObjReader, MalformedStatementsAreErrors) {
  TempFolder folder;
  EXPECT_EQ(read_error(folder.write("a.obj", "v 0 0 0\nv 1 abc 0\n")),
            "a.obj: line 2: bad number 'abc' in 'v' statement");
  EXPECT_EQ(read_error(folder.write("b.obj", "v 0 0\n")),
            "b.obj: line 1: 'v' statement has 2 values (at least 3 required)");
  EXPECT_EQ(read_error(folder.write("c.obj", "v nan 0 0\n")),
            "c.obj: line 1: 'v' value 'nan' is not a finite number");
  EXPECT_EQ(read_error(folder.write("d.obj", "v 1e39 0 0\n")),
            "d.obj: line 1: 'v' value '1e39' does not fit a float");
  EXPECT_EQ(read_error(folder.write("e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2x 3\n")),
            "e.obj: line 4: unexpected 'x' in face statement");
  EXPECT_EQ(read_error(folder.write("f.obj", "v 0 0 0\nf 1/a 1 1\n")),
            "f.obj: line 2: bad face index 'a'");
  EXPECT_NE(read_error(folder.path() / "missing.obj").find("missing.obj"), std::string::npos);
}

TEST(ObjReader, TolerantOfCommentsContinuationsAndUnsupportedStatements) {
  TempFolder folder;
  const auto file = folder.write("odd.obj",
                                 "# comment\r\n"
                                 "v 0 0 0 # trailing comment\r\n"
                                 "v +1 0 0\r\n\tv 0 1 1e-50\r\n"
                                 "s 1\r\ncstype bspline\r\ncurv 0 1 1 2\r\ncurv 0 1 2 3\r\n"
                                 "# exported from C:\\models\\\r\n"
                                 "f 1 \\\r\n 2 3\r\n"
                                 "f 1 2\r\n");
  const Loaded loaded = load(file);
  const auto& primitive = only_primitive(loaded.scene);
  EXPECT_EQ(indices(loaded.scene, primitive).size(), 3u);
  EXPECT_EQ(attribute(loaded.scene, primitive, "POSITION")[3], 1.0);
  EXPECT_TRUE(
      any_warning_contains(loaded, "odd.obj: line 6: unsupported statement 'cstype' ignored"))
      << all_warnings(loaded);
  EXPECT_TRUE(any_warning_contains(
      loaded, "odd.obj: line 7: unsupported statement 'curv' ignored (2 times)"))
      << all_warnings(loaded);
  EXPECT_TRUE(
      any_warning_contains(loaded, "odd.obj: line 12: face with fewer than 3 vertices ignored"))
      << all_warnings(loaded);
  EXPECT_EQ(loaded.warnings.size(), 3u) << all_warnings(loaded);
}

TEST(ObjReader, EmptyFileGivesAnEmptyScene) {
  TempFolder folder;
  for (const std::string& text :
       {std::string(), std::string("# nothing\n\n  \n"), std::string("v 0 0 0\nv 1 0 0\n")}) {
    const Loaded loaded = load(folder.write("empty.obj", text));
    EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
    EXPECT_TRUE(loaded.scene.document.meshes.empty());
    EXPECT_TRUE(loaded.scene.document.nodes.empty());
    ASSERT_EQ(loaded.scene.document.scenes.size(), 1u);
    EXPECT_TRUE(loaded.scene.document.scenes[0].nodes.empty());
    check_scene(loaded.scene, "empty.obj");
  }
}

TEST(ObjReader, SelfIntersectingPolygonIsWarnedAndKeepsItsVectorArea) {
  TempFolder folder;
  // A pentagram: corners of a regular pentagon visited every second one.
  std::ostringstream obj;
  std::vector<Vec3> corners;
  for (int i = 0; i < 5; ++i) {
    const double angle = 2 * std::numbers::pi * ((2 * i) % 5) / 5;
    corners.push_back({std::cos(angle), std::sin(angle), 0});
  }
  for (int i = 0; i < 5; ++i) {
    const double angle = 2 * std::numbers::pi * i / 5;
    obj << "v " << std::cos(angle) << " " << std::sin(angle) << " 0\n";
  }
  obj << "f 1 3 5 2 4\n";
  const Loaded loaded = load(folder.write("star.obj", obj.str()));
  EXPECT_TRUE(any_warning_contains(loaded, "star.obj: line 6: self-intersecting polygon"))
      << all_warnings(loaded);
  const auto& primitive = only_primitive(loaded.scene);
  EXPECT_EQ(indices(loaded.scene, primitive).size(), 9u);
  const Vec3 got = vector_area_sum(loaded.scene, primitive);
  const Vec3 expected = newell(corners);
  EXPECT_NEAR(got[2], expected[2], 1e-5);
}

TEST(ObjReader, DegenerateFacesAreKeptAsRead) {
  TempFolder folder;
  const auto file = folder.write("flat.obj",
                                 "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\n"
                                 "f 1 2 3\n"      // collinear triangle: passes through
                                 "f 1 1 2\n"      // repeated vertex
                                 "f 1 2 3 4\n");  // collinear quad: fanned, with a warning
  const Loaded loaded = load(file);
  EXPECT_EQ(indices(loaded.scene, only_primitive(loaded.scene)).size(), 3u * 4);
  EXPECT_TRUE(any_warning_contains(loaded, "degenerate polygon")) << all_warnings(loaded);
}

TEST(ObjReader, FilesAndFacesBeyondTheLimitsAreRefused) {
  TempFolder folder;
  std::ostringstream obj;
  for (int i = 0; i < 3000; ++i) {
    obj << "v " << std::cos(i * 0.001) << " " << std::sin(i * 0.001) << " 0\n";
  }
  obj << "f";
  for (int i = 1; i <= 3000; ++i) obj << " " << i;
  obj << "\n";
  const auto file = folder.write("big.obj", obj.str());
  ReadOptions small;
  small.max_bytes = 200000;  // the file fits, a 3000-corner face does not (limit 1024)
  EXPECT_EQ(read_error(file, small),
            "big.obj: line 3001: face with 3000 vertices exceeds the limit of 1024 (from the "
            "200000-byte limit)");
  small.max_bytes = 1000;
  EXPECT_NE(read_error(file, small).find("more than the limit of 1000"), std::string::npos)
      << read_error(file, small);
}

// A 100k-corner face must take linear memory and bounded time, convex (fan) or not (CGAL).
TEST(ObjReader, HundredThousandCornerFacesInBoundedTime) {
  TempFolder folder;
  constexpr int n = 100000;
  for (const bool star : {false, true}) {
    std::ostringstream obj;
    obj.precision(9);
    std::vector<Vec3> corners;
    for (int i = 0; i < n; ++i) {
      const double angle = 2 * std::numbers::pi * i / n;
      const double radius = star && i % 2 ? 0.999 : 1.0;  // every other corner pulled in
      corners.push_back({radius * std::cos(angle), radius * std::sin(angle), 0});
      obj << "v " << corners.back()[0] << " " << corners.back()[1] << " 0\n";
    }
    obj << "f";
    for (int i = 1; i <= n; ++i) obj << " " << i;
    obj << "\n";
    const auto file = folder.write("huge.obj", obj.str());
    const auto start = std::chrono::steady_clock::now();
    const Loaded loaded = load(file);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 10.0);
    const auto& primitive = only_primitive(loaded.scene);
    EXPECT_EQ(indices(loaded.scene, primitive).size(), 3u * (n - 2)) << (star ? "star" : "circle");
    // Read back as floats: compare with the polygon's area within float accuracy.
    EXPECT_NEAR(area_sum(loaded.scene, primitive), 0.5 * norm(newell(corners)), 1e-4)
        << (star ? "star" : "circle");
    EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
  }
}

}  // namespace
}  // namespace curvify::test
