// The format's one home (curvify/curved_space.h): a curved document built here turns into its
// Euclidean fallback, and the root it carried reads back before that.
#include <gtest/gtest.h>

#include <algorithm>

#include "curvify/curved_space.h"

namespace curvify {
namespace {

// A triangle whose primitive carries the 4D attributes and a frame, on a node with a matrix,
// under a hyperbolic root at R = 2. Another extension sits beside ours everywhere.
tinygltf::Model curved_document() {
  tinygltf::Model doc;
  tinygltf::Primitive p;
  for (const char* name : {"POSITION", "NORMAL", "_POSITION4D", "_NORMAL4D", "_TANGENT4D"})
    p.attributes[name] = int(p.attributes.size());
  Mat4 frame = Mat4::identity();
  frame.m[12] = 0.5;
  curved_space::set_primitive_frame(p, frame);
  p.extensions["OTHER_extension"] = tinygltf::Value(tinygltf::Value::Object{});
  doc.meshes.emplace_back().primitives.push_back(p);
  tinygltf::Node& node = doc.nodes.emplace_back();
  node.mesh = 0;
  curved_space::set_node_matrix(node, Mat4::identity());
  node.extensions["OTHER_extension"] = tinygltf::Value(tinygltf::Value::Object{});
  curved_space::Root root;
  root.geometry = Geometry::hyperbolic;
  root.radius = 2;
  curved_space::write_root(doc, root);
  doc.extensionsUsed.push_back("OTHER_extension");
  doc.extensionsRequired.push_back(std::string(curved_space::kExtension));  // a writer's mistake
  return doc;
}

TEST(CurvedSpace, RemoveLeavesTheEuclideanFallback) {
  tinygltf::Model doc = curved_document();
  ASSERT_TRUE(curved_space::is_curved(doc));
  const std::optional<curved_space::Root> root = curved_space::read_root(doc, "t.gltf");
  ASSERT_TRUE(root);
  EXPECT_EQ(root->geometry, Geometry::hyperbolic);
  EXPECT_EQ(root->radius, 2);
  ASSERT_TRUE(curved_space::node_matrix(doc.nodes[0]));
  ASSERT_TRUE(curved_space::primitive_frame(doc.meshes[0].primitives[0]));

  curved_space::remove(doc);
  EXPECT_FALSE(curved_space::is_curved(doc));
  EXPECT_FALSE(curved_space::read_root(doc, "t.gltf"));
  const std::string name(curved_space::kExtension);
  EXPECT_EQ(std::count(doc.extensionsUsed.begin(), doc.extensionsUsed.end(), name), 0);
  EXPECT_EQ(std::count(doc.extensionsRequired.begin(), doc.extensionsRequired.end(), name), 0);
  EXPECT_EQ(doc.extensionsUsed, std::vector<std::string>{"OTHER_extension"});
  EXPECT_FALSE(curved_space::node_matrix(doc.nodes[0]));
  EXPECT_EQ(doc.nodes[0].extensions.count("OTHER_extension"), 1u);
  const tinygltf::Primitive& p = doc.meshes[0].primitives[0];
  EXPECT_FALSE(curved_space::primitive_frame(p));
  EXPECT_EQ(p.extensions.count("OTHER_extension"), 1u);
  for (const std::string_view attribute : curved_space::kAttributes)
    EXPECT_EQ(p.attributes.count(std::string(attribute)), 0u) << attribute;
  // The Euclidean attributes keep their accessors.
  EXPECT_EQ(p.attributes.at("POSITION"), 0);
  EXPECT_EQ(p.attributes.at("NORMAL"), 1);
}

}  // namespace
}  // namespace curvify
