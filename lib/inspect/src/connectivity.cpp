// Welded connectivity with OpenMesh: the manifold part as a TriMesh (faces OpenMesh accepts),
// the rest counted, and boundary edges by position. OpenMesh aborts on a face with a repeated
// vertex and rejects non-manifold faces while printing to its error stream, so every face is
// checked first (the tests of PolyConnectivity::add_face, without side effects).
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <array>
#include <map>
#include <span>

#include "curvify/inspect.h"

namespace curvify {

namespace {

struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  VertexAttributes(0);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
  EdgeAttributes(0);
  FaceAttributes(0);
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
using VH = OpenMesh::VertexHandle;
using HH = OpenMesh::HalfedgeHandle;

// Every vertex on the boundary, every existing halfedge free, at most one patch re-link (which
// must find a gap); a triangle that is the reverse of an existing face is refused too.
bool can_add_face(const Mesh& mesh, const VH (&v)[3]) {
  HH h[3];
  for (int i = 0; i < 3; ++i) {
    if (!mesh.is_boundary(v[i])) return false;
    h[i] = mesh.find_halfedge(v[i], v[(i + 1) % 3]);
    if (h[i].is_valid() && !mesh.is_boundary(h[i])) return false;
  }
  const HH back = mesh.find_halfedge(v[1], v[0]);
  if (back.is_valid() && !mesh.is_boundary(back) &&
      mesh.to_vertex_handle(mesh.next_halfedge_handle(back)) == v[2])
    return false;
  int relinks = 0;
  for (int i = 0; i < 3; ++i) {
    const HH inner_prev = h[i], inner_next = h[(i + 1) % 3];
    if (!inner_prev.is_valid() || !inner_next.is_valid()) continue;
    if (mesh.next_halfedge_handle(inner_prev) == inner_next) continue;
    if (++relinks > 1) return false;
    HH boundary_prev = mesh.opposite_halfedge_handle(inner_next);
    std::size_t guard = 0;
    do {
      boundary_prev = mesh.opposite_halfedge_handle(mesh.next_halfedge_handle(boundary_prev));
      if (++guard > mesh.n_halfedges()) return false;
    } while (!mesh.is_boundary(boundary_prev));
    if (boundary_prev == inner_prev) return false;
  }
  return true;
}

// Welding by exact position (-0 == +0), ids in order of first appearance.
std::vector<std::uint32_t> weld(std::span<const TriangleList> lists, std::vector<Vec3>& welded) {
  std::map<std::array<double, 3>, std::uint32_t> ids;
  std::vector<std::uint32_t> id;
  for (const TriangleList& l : lists)
    for (const Vec3& p : l.positions) {
      const auto [it, fresh] = ids.emplace(std::array<double, 3>{p.x + 0.0, p.y + 0.0, p.z + 0.0},
                                           std::uint32_t(welded.size()));
      if (fresh) welded.push_back(p);
      id.push_back(it->second);
    }
  return id;
}

}  // namespace

Connectivity analyze_connectivity(std::span<const TriangleList> lists) {
  std::vector<Vec3> welded;
  const std::vector<std::uint32_t> id = weld(lists, welded);
  Connectivity c;
  c.vertices = welded.size();
  Mesh mesh;
  for (const Vec3& p : welded) mesh.add_vertex(Mesh::Point(p.x, p.y, p.z));
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> uses;
  std::uint32_t base = 0;
  for (const TriangleList& p : lists) {
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
      ++c.faces;
      const std::uint32_t a[3] = {id[base + p.indices[t]], id[base + p.indices[t + 1]],
                                  id[base + p.indices[t + 2]]};
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t u = std::min(a[e], a[(e + 1) % 3]), v = std::max(a[e], a[(e + 1) % 3]);
        if (u != v) ++uses[{u, v}];
      }
      if (a[0] == a[1] || a[1] == a[2] || a[0] == a[2]) {
        ++c.degenerate_faces;
        continue;
      }
      const VH v[3] = {VH(int(a[0])), VH(int(a[1])), VH(int(a[2]))};
      if (can_add_face(mesh, v) && mesh.add_face(v[0], v[1], v[2]).is_valid())
        ++c.manifold_faces;
      else
        ++c.nonmanifold_faces;
    }
    base += std::uint32_t(p.positions.size());
  }
  for (const auto& [edge, n] : uses) c.boundary_edges += n == 1;
  return c;
}

}  // namespace curvify
