// analyze_connectivity (OpenMesh): closed, open, non-manifold and degenerate triangle lists.
#include <gtest/gtest.h>

#include "../convert/convert_checks.h"
#include "curvify/inspect.h"

namespace curvify::test {
namespace {

TEST(Connectivity, ClosedOpenNonManifoldAndDegenerate) {
  auto patch_of = [](const MeshSpec& m, std::vector<Vec3>& positions) {
    positions.clear();
    for (std::size_t i = 0; i < m.positions.size(); i += 3)
      positions.push_back({m.positions[i], m.positions[i + 1], m.positions[i + 2]});
    return TriangleList{positions, m.indices};
  };
  std::vector<Vec3> p;
  const MeshSpec c = cube({}, 2);
  TriangleList patch = patch_of(c, p);
  Connectivity k = analyze_connectivity(std::span(&patch, 1));
  EXPECT_TRUE(k.closed());
  EXPECT_EQ(k.vertices, 8u);  // 24 attribute vertices welded by position
  EXPECT_EQ(k.manifold_faces, 12u);
  const MeshSpec gm = grid({}, 2, 3);
  patch = patch_of(gm, p);
  k = analyze_connectivity(std::span(&patch, 1));
  EXPECT_FALSE(k.closed());
  EXPECT_EQ(k.boundary_edges, 12u);
  MeshSpec fin;
  fin.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
  fin.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 0, 2};
  patch = patch_of(fin, p);
  k = analyze_connectivity(std::span(&patch, 1));
  EXPECT_EQ(k.faces, 4u);
  EXPECT_EQ(k.manifold_faces, 2u);
  EXPECT_EQ(k.nonmanifold_faces, 1u);
  EXPECT_EQ(k.degenerate_faces, 1u);
}

}  // namespace
}  // namespace curvify::test
