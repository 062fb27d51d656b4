// The one node walk (curvify/node_tree.h): parents, parents-first order, and what invalid
// hierarchies (links out of range, own children, second parents, cycles) leave of it.
#include <gtest/gtest.h>

#include "curvify/node_tree.h"

namespace curvify {
namespace {

// A document of n nodes; children[i] lists node i's children.
tinygltf::Model nodes(const std::vector<std::vector<int>>& children) {
  tinygltf::Model m;
  for (const auto& c : children) {
    tinygltf::Node node;
    node.children = c;
    m.nodes.push_back(node);
  }
  return m;
}

std::vector<int> walked(const NodeTree& tree, std::vector<int> roots) {
  std::vector<int> out;
  for (const NodeTree::Visit& v : tree.walk(roots)) out.push_back(v.node);
  return out;
}

TEST(NodeTree, ParentsComeBeforeChildrenInListedOrder) {
  // 0 -> {3, 1}, 3 -> {2}; 4 is a second root; children listed before their parents' index.
  const NodeTree tree = node_tree(nodes({{3, 1}, {}, {}, {2}, {}}));
  EXPECT_EQ(tree.parent, (std::vector<int>{-1, 0, 3, 0, -1}));
  EXPECT_EQ(tree.roots(), (std::vector<int>{0, 4}));
  EXPECT_EQ(tree.order, (std::vector<int>{0, 3, 2, 1, 4}));
  EXPECT_TRUE(tree.problems.empty());
  const std::vector<NodeTree::Visit> visits = tree.walk(std::vector<int>{0});
  ASSERT_EQ(visits.size(), 4u);
  EXPECT_EQ(visits[0].parent, -1);
  EXPECT_EQ(visits[1].node, 3);
  EXPECT_EQ(visits[1].parent, 0);
  EXPECT_EQ(visits[2].node, 2);
  EXPECT_EQ(visits[2].parent, 3);
}

TEST(NodeTree, WorldTransformsComposeParentFirst) {
  // Numbers compose like transforms here: world = parent's world * local.
  const NodeTree tree = node_tree(nodes({{}, {0}, {1}}));
  EXPECT_EQ(world_transforms(tree, std::vector<int>{2, 3, 5}), (std::vector<int>{30, 15, 5}));
}

TEST(NodeTree, InvalidLinksAreProblemsInListedOrderAndNoLinks) {
  const NodeTree tree = node_tree(nodes({{1, 7, 0}, {}, {1}}));
  using Kind = NodeTree::Problem::Kind;
  ASSERT_EQ(tree.problems.size(), 3u);
  EXPECT_EQ(tree.problems[0].kind, Kind::child_out_of_range);
  EXPECT_EQ(tree.problems[0].child, 7);
  EXPECT_EQ(tree.problems[1].kind, Kind::own_child);
  EXPECT_EQ(tree.problems[1].node, 0);
  EXPECT_EQ(tree.problems[2].kind, Kind::second_parent);
  EXPECT_EQ(tree.problems[2].node, 2);
  EXPECT_EQ(tree.problems[2].child, 1);
  // The first parent keeps the child; every node is still reached, once.
  EXPECT_EQ(tree.parent, (std::vector<int>{-1, 0, -1}));
  EXPECT_EQ(tree.order, (std::vector<int>{0, 1, 2}));
}

TEST(NodeTree, NodesOnOrBelowACycleAreReachedByNoWalk) {
  // 0 <-> 1 a cycle with 2 below it; 3 -> 4 a tree.
  const NodeTree tree = node_tree(nodes({{1}, {0, 2}, {}, {4}, {}}));
  EXPECT_EQ(tree.order, (std::vector<int>{3, 4}));
  EXPECT_EQ(world_transforms(tree, std::vector<int>{2, 3, 5, 7, 11}),
            (std::vector<int>{2, 3, 5, 7, 77}));
  // A scene that lists a node of the cycle walks what it can, each node once.
  EXPECT_EQ(walked(tree, {1, 0, 9, -1}), (std::vector<int>{1, 0, 2}));
}

TEST(NodeTree, AListedNodeAlreadyReachedIsSkipped) {
  const NodeTree tree = node_tree(nodes({{1}, {}}));
  EXPECT_EQ(walked(tree, {0, 1, 0}), (std::vector<int>{0, 1}));
  // Listed before its parent, a child starts a walk of its own and is not visited again.
  const std::vector<NodeTree::Visit> v = tree.walk(std::vector<int>{1, 0});
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].node, 1);
  EXPECT_EQ(v[0].parent, -1);
  EXPECT_EQ(v[1].node, 0);
}

TEST(NodeTree, HundredThousandDeepChainWithoutRecursion) {
  std::vector<std::vector<int>> children(100000);
  for (int i = 0; i + 1 < 100000; ++i) children[std::size_t(i)] = {i + 1};
  const NodeTree tree = node_tree(nodes(children));
  ASSERT_EQ(tree.order.size(), 100000u);
  EXPECT_EQ(tree.order.back(), 99999);
  EXPECT_EQ(tree.parent.back(), 99998);
}

}  // namespace
}  // namespace curvify
