#include "curvify/node_tree.h"

namespace curvify {

NodeTree node_tree(const tinygltf::Model& doc) {
  using Kind = NodeTree::Problem::Kind;
  NodeTree tree;
  const std::size_t n = doc.nodes.size();
  tree.parent.assign(n, -1);
  tree.children.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const int child : doc.nodes[i].children) {
      if (child < 0 || std::size_t(child) >= n) {
        tree.problems.push_back({Kind::child_out_of_range, int(i), child});
      } else if (std::size_t(child) == i) {
        tree.problems.push_back({Kind::own_child, int(i), child});
      } else if (tree.parent[std::size_t(child)] != -1) {
        tree.problems.push_back({Kind::second_parent, int(i), child});
      } else {
        tree.parent[std::size_t(child)] = int(i);
        tree.children[i].push_back(child);
      }
    }
  const std::vector<int> roots = tree.roots();
  for (const NodeTree::Visit& v : tree.walk(roots)) tree.order.push_back(v.node);
  return tree;
}

std::vector<int> NodeTree::roots() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < parent.size(); ++i)
    if (parent[i] < 0) out.push_back(int(i));
  return out;
}

std::vector<NodeTree::Visit> NodeTree::walk(std::span<const int> roots) const {
  std::vector<Visit> out;
  std::vector<char> reached(parent.size(), 0);
  std::vector<Visit> stack;
  for (const int root : roots) {
    if (root < 0 || std::size_t(root) >= parent.size() || reached[std::size_t(root)]) continue;
    stack.push_back({root, -1});
    while (!stack.empty()) {
      const Visit v = stack.back();
      stack.pop_back();
      // A child is entered from its parent only, so only a listed root can be reached twice.
      if (reached[std::size_t(v.node)]) continue;
      reached[std::size_t(v.node)] = 1;
      out.push_back(v);
      const std::vector<int>& ch = children[std::size_t(v.node)];
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back({*it, v.node});
    }
  }
  return out;
}

}  // namespace curvify
