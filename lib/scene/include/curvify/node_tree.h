// The node hierarchy of a glTF document, read once for every walk over it (the reader's check,
// convert's placement, posing, curvify-inspect). Cycle-safe and tolerant of invalid input: a
// child index out of range or a node listed as its own child is a problem and no link, a node
// listed by a second parent keeps its first one (the lowest index), nodes on a cycle or below
// one are reached by no walk. Strict readers fail on problems and unreached nodes; viewers and
// the inspector go on with what is reachable. No recursion: chains 100,000 deep are valid.
#pragma once

#include <span>
#include <vector>

#include <tiny_gltf.h>

namespace curvify {

struct NodeTree {
  // What makes a hierarchy invalid, in the order of the nodes and their children lists.
  struct Problem {
    enum class Kind { child_out_of_range, own_child, second_parent } kind;
    int node;   // the node whose children list holds the link
    int child;  // the child index it lists
  };
  // A node reached by a walk, and its parent in that walk (-1 for a root of the walk).
  struct Visit {
    int node, parent;
  };

  std::vector<int> parent;                 // -1 for a root
  std::vector<std::vector<int>> children;  // the nodes each is the parent of, in listed order
  std::vector<Problem> problems;
  // Every reachable node, parents first: depth-first preorder from the roots in index order,
  // children in their listed order. Shorter than parent exactly when some node is on or below a
  // cycle.
  std::vector<int> order;

  std::vector<int> roots() const;
  // The subtrees of `roots` (a scene's list) in preorder, each node once: a listed node that
  // is out of range or already reached is skipped, a child only entered from its parent.
  std::vector<Visit> walk(std::span<const int> roots) const;
};

NodeTree node_tree(const tinygltf::Model& doc);

// Each node's world transform from local ones, parents first (world = parent's world * local);
// a node that no walk reaches keeps its local transform. T: any type with operator*.
template <class T>
std::vector<T> world_transforms(const NodeTree& tree, std::vector<T> local) {
  for (const int node : tree.order)
    if (const int p = tree.parent[std::size_t(node)]; p >= 0)
      local[std::size_t(node)] = local[std::size_t(p)] * local[std::size_t(node)];
  return local;
}

}  // namespace curvify
