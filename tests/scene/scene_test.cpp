// The scene model: typed accessor access (exact values worked out by hand) and the
// consistency checks on tiny documents.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "curvify/scene.h"

namespace curvify {
namespace {

AccessorData raw(int component_type, int type, bool normalized, std::vector<std::uint8_t> bytes) {
  AccessorData a;
  a.component_type = component_type;
  a.type = type;
  a.normalized = normalized;
  a.count = bytes.size() / a.element_size();
  a.bytes = std::move(bytes);
  return a;
}

std::string error_of(const Scene& s) {
  try {
    check_scene(s, "t.gltf");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// One triangle: 3 positions, indices 0 1 2, one node.
Scene triangle() {
  Scene s;
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  p.attributes["POSITION"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, positions), "pos");
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  p.indices = s.add_accessor(AccessorData::from_indices(indices));
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(p);
  s.document.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  s.document.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  s.document.scenes.push_back(scene);
  s.document.defaultScene = 0;
  return s;
}

TEST(ComponentSizes, MatchGltf) {
  EXPECT_EQ(component_count(TINYGLTF_TYPE_SCALAR), 1);
  EXPECT_EQ(component_count(TINYGLTF_TYPE_VEC3), 3);
  EXPECT_EQ(component_count(TINYGLTF_TYPE_MAT3), 9);
  EXPECT_EQ(component_count(TINYGLTF_TYPE_MAT4), 16);
  EXPECT_EQ(component_count(12345), 0);
  EXPECT_EQ(component_size(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE), 1);
  EXPECT_EQ(component_size(TINYGLTF_COMPONENT_TYPE_SHORT), 2);
  EXPECT_EQ(component_size(TINYGLTF_COMPONENT_TYPE_FLOAT), 4);
  EXPECT_EQ(component_size(0), 0);
}

TEST(AccessorData, NormalizedIntegersFollowGltfRules) {
  const auto ub =
      raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_SCALAR, true, {0, 51, 255});
  EXPECT_DOUBLE_EQ(ub.get(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(ub.get(1, 0), 0.2);
  EXPECT_DOUBLE_EQ(ub.get(2, 0), 1.0);
  // BYTE: max(c / 127, -1), so -128 and -127 both give -1.
  const auto sb = raw(TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_SCALAR, true, {0x80, 0x81, 127});
  EXPECT_DOUBLE_EQ(sb.get(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(sb.get(1, 0), -1.0);
  EXPECT_DOUBLE_EQ(sb.get(2, 0), 1.0);
  const auto us =
      raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, true, {0xFF, 0xFF});
  EXPECT_DOUBLE_EQ(us.get(0, 0), 1.0);
  const auto plain =
      raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, false, {0x34, 0x12});
  EXPECT_DOUBLE_EQ(plain.get(0, 0), 0x1234);
}

TEST(AccessorData, SetQuantizesRoundsAndClamps) {
  auto ub = raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC2, true, {0, 0});
  ub.set(0, 0, 0.5);  // 127.5 rounds to 128
  ub.set(0, 1, 7.0);  // clamped to 1
  EXPECT_EQ(ub.bytes[0], 128);
  EXPECT_EQ(ub.bytes[1], 255);
  auto sb = raw(TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_SCALAR, true, {0});
  sb.set(0, 0, -1.0);
  EXPECT_EQ(std::int8_t(sb.bytes[0]), -127);
  auto us = raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, false, {0, 0});
  us.set(0, 0, 70000.0);
  EXPECT_DOUBLE_EQ(us.get(0, 0), 65535);
  us.set(0, 0, -3.0);
  EXPECT_DOUBLE_EQ(us.get(0, 0), 0);
  us.set(0, 0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(us.get(0, 0), 0);
  auto f = AccessorData::from_floats(TINYGLTF_TYPE_VEC3, std::vector<float>{1, 2, 3});
  f.set(0, 2, 0.25);
  EXPECT_DOUBLE_EQ(f.get(0, 2), 0.25);
}

TEST(AccessorData, OutOfRangeElementsThrow) {
  const auto f = AccessorData::from_floats(TINYGLTF_TYPE_VEC2, std::vector<float>{1, 2, 3, 4});
  EXPECT_EQ(f.count, 2u);
  EXPECT_THROW(f.get(2, 0), Error);
  EXPECT_THROW(f.get(0, 2), Error);
  EXPECT_THROW(f.get(0, -1), Error);
}

TEST(AccessorData, FromFloatsNeedsWholeElements) {
  EXPECT_THROW(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, std::vector<float>{1, 2}), Error);
  EXPECT_THROW(AccessorData::from_floats(999, std::vector<float>{1}), Error);
  const auto m = AccessorData::from_floats(TINYGLTF_TYPE_MAT2, std::vector<float>{1, 2, 3, 4});
  EXPECT_EQ(m.count, 1u);
  EXPECT_EQ(m.element_size(), 16u);
}

TEST(AccessorData, IndicesAndDoublesConvert) {
  const auto us =
      raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, false, {1, 0, 0xFF, 0xFF});
  EXPECT_EQ(us.to_indices(), (std::vector<std::uint32_t>{1, 65535}));
  const auto ub = raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_SCALAR, false, {7, 9});
  EXPECT_EQ(ub.to_indices(), (std::vector<std::uint32_t>{7, 9}));
  const auto idx = AccessorData::from_indices(std::vector<std::uint32_t>{4, 5, 6});
  EXPECT_EQ(idx.component_type, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  EXPECT_EQ(idx.to_indices(), (std::vector<std::uint32_t>{4, 5, 6}));
  const auto f = AccessorData::from_floats(TINYGLTF_TYPE_SCALAR, std::vector<float>{1.5f});
  EXPECT_THROW(f.to_indices(), Error);
  EXPECT_EQ(f.to_doubles(), std::vector<double>{1.5});
  const auto n = raw(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC2, true, {0, 255});
  EXPECT_EQ(n.to_doubles(), (std::vector<double>{0.0, 1.0}));
  EXPECT_THROW(n.to_indices(), Error);
}

TEST(Scene, AddAccessorKeepsDocumentAndDataInStep) {
  Scene s;
  const int a = s.add_accessor(
      AccessorData::from_floats(TINYGLTF_TYPE_VEC2, std::vector<float>{1, 2, 3, 4}), "uv");
  EXPECT_EQ(a, 0);
  ASSERT_EQ(s.document.accessors.size(), 1u);
  EXPECT_EQ(s.document.accessors[0].name, "uv");
  EXPECT_EQ(s.document.accessors[0].count, 2u);
  EXPECT_EQ(s.document.accessors[0].type, TINYGLTF_TYPE_VEC2);
  EXPECT_EQ(s.document.accessors[0].bufferView, -1);
  EXPECT_EQ(s.accessor(0).count, 2u);
  EXPECT_THROW(s.accessor(1), Error);
  EXPECT_THROW(s.accessor(-1), Error);
  EXPECT_NO_THROW(check_scene(s, "t"));
}

TEST(CheckScene, AcceptsATriangle) {
  EXPECT_EQ(error_of(triangle()), "");
}

TEST(CheckScene, RefusesDataThatDisagreesWithTheDocument) {
  Scene s = triangle();
  s.document.accessors[0].count = 4;
  EXPECT_NE(error_of(s).find("t.gltf: accessors[0]: count 4 differs"), std::string::npos)
      << error_of(s);
  s = triangle();
  s.data.pop_back();
  EXPECT_NE(error_of(s).find("2 accessors but 1 data arrays"), std::string::npos) << error_of(s);
}

TEST(CheckScene, RefusesOutOfRangeReferences) {
  Scene s = triangle();
  s.document.meshes[0].primitives[0].attributes["NORMAL"] = 9;
  EXPECT_EQ(error_of(s),
            "t.gltf: meshes[0].primitives[0]: attributes.NORMAL refers to accessors[9] but there "
            "are 2 accessors");
  s = triangle();
  s.document.nodes[0].mesh = 3;
  EXPECT_EQ(error_of(s), "t.gltf: nodes[0]: mesh refers to meshes[3] but there are 1 meshes");
  s = triangle();
  s.document.meshes[0].primitives[0].material = 0;
  EXPECT_NE(error_of(s).find("material refers to materials[0]"), std::string::npos);
  s = triangle();
  s.document.defaultScene = 2;
  EXPECT_NE(error_of(s).find("scene refers to scenes[2]"), std::string::npos);
  s = triangle();
  s.document.meshes[0].primitives[0].mode = 9;
  EXPECT_NE(error_of(s).find("mode 9"), std::string::npos);
}

TEST(CheckScene, RefusesCyclesAndSharedChildren) {
  Scene s = triangle();
  s.document.nodes.resize(3);
  s.document.nodes[0].children = {1};
  s.document.nodes[1].children = {2};
  s.document.nodes[2].children = {1};
  EXPECT_NE(error_of(s).find("node has two parents"), std::string::npos) << error_of(s);
  s.document.nodes[0].children = {};
  EXPECT_NE(error_of(s).find("cycle"), std::string::npos) << error_of(s);
  s.document.nodes[2].children = {2};
  s.document.nodes[1].children = {};
  EXPECT_NE(error_of(s).find("nodes[2]: node is its own child"), std::string::npos) << error_of(s);
}

TEST(CheckScene, RefusesIndicesPastTheVertices) {
  Scene s = triangle();
  std::uint32_t three = 3;
  std::memcpy(s.data[1].bytes.data() + 8, &three, 4);
  EXPECT_EQ(
      error_of(s),
      "t.gltf: meshes[0].primitives[0]: index 3 in accessors[1] is not below the vertex count 3");
}

TEST(CheckScene, RefusesAttributesOfDifferentCounts) {
  Scene s = triangle();
  s.document.meshes[0].primitives[0].attributes["NORMAL"] =
      s.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, std::vector<float>{0, 0, 1}));
  EXPECT_NE(error_of(s).find("attribute POSITION has 3 elements but NORMAL has 1"),
            std::string::npos)
      << error_of(s);
}

TEST(Error, WhatJoinsThePlaceAndTheDetail) {
  const Error full(ErrorKind::budget, {"duck.gltf", "accessors[7]"}, "too big", Limit::bytes);
  EXPECT_STREQ(full.what(), "duck.gltf: accessors[7]: too big");
  EXPECT_EQ(full.kind(), ErrorKind::budget);
  EXPECT_EQ(full.limit(), Limit::bytes);
  EXPECT_EQ(full.place().file, "duck.gltf");
  EXPECT_EQ(full.place().where, "accessors[7]");
  EXPECT_EQ(full.detail(), "too big");
  EXPECT_STREQ(Error(ErrorKind::io, {"out.glb", ""}, "cannot write").what(),
               "out.glb: cannot write");
  EXPECT_STREQ(Error(ErrorKind::input, {"", "meshes[0]"}, "empty").what(), "meshes[0]: empty");
  const Error text("a.obj: line 3: bad");
  EXPECT_EQ(text.kind(), ErrorKind::input);
  EXPECT_STREQ(text.what(), "a.obj: line 3: bad");
}

TEST(ErrorDeathTest, CheckAbortsNamingTheCondition) {
  EXPECT_DEATH(CURVIFY_CHECK(1 + 1 == 3), "CURVIFY_CHECK\\(1 \\+ 1 == 3\\) failed");
}

// Strips and fans after the glTF spec (3.7.2.1): every triangle keeps the first one's
// orientation (a strip's odd triangles swap their last two corners).
TEST(TriangleList, StripsAndFansFollowTheSpec) {
  const std::vector<std::uint32_t> v = {10, 11, 12, 13, 14};
  EXPECT_EQ(triangle_list(TINYGLTF_MODE_TRIANGLE_STRIP, v),
            (std::vector<std::uint32_t>{10, 11, 12, 11, 13, 12, 12, 13, 14}));
  EXPECT_EQ(triangle_list(TINYGLTF_MODE_TRIANGLE_FAN, v),
            (std::vector<std::uint32_t>{11, 12, 10, 12, 13, 10, 13, 14, 10}));
  EXPECT_TRUE(triangle_list(TINYGLTF_MODE_TRIANGLE_STRIP, {1, 2}).empty());
  EXPECT_EQ(triangle_list(TINYGLTF_MODE_TRIANGLES, v), v);
}

}  // namespace
}  // namespace curvify
