// One placed mesh unit's conversion (meshes.cpp runs it for every unit), in three phases:
//   prepare.cpp  bake the unit's Euclidean transform into the vertex data (positions, normals by
//                the cofactor matrix, tangents, morph deltas; winding reversed for a negative
//                determinant), repair directions, gather the triangles that refine;
//   refine.cpp   refinement and attribute interpolation (the parallel phase), and the
//                refinements that finish runs after it (morph target and skinned poses,
//                lines);
//   finish.cpp   the results into the scene in unit order, certification, porting (port.cpp).
#pragma once

#include <cstdint>
#include <exception>
#include <map>
#include <numeric>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "converter.h"

namespace curvify::convert_detail {

// What a baked accessor holds: bake maps each role its own way.
enum class Role { position, normal, tangent, position_delta, normal_delta, tangent_delta };

inline std::string prim_name(int mesh, std::size_t prim) {
  return "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(prim) + "]";
}

inline int mode_of(const tinygltf::Primitive& p) {
  return p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
}

inline bool is_line_mode(int mode) {
  return mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
         mode == TINYGLTF_MODE_LINE_STRIP;
}

// The primitive's vertex indices (an explicit list for non-indexed primitives).
inline std::vector<std::uint32_t> indices_of(const Converter& c, const tinygltf::Primitive& p,
                                             std::size_t vertex_count, const std::string& where) {
  std::vector<std::uint32_t> idx;
  if (p.indices >= 0) {
    idx = c.scene.accessor(p.indices).to_indices();
    for (const std::uint32_t i : idx)
      if (i >= vertex_count)
        c.fail(where + ": index " + std::to_string(i) + " is out of range (" +
               std::to_string(vertex_count) + " vertices)");
  } else {
    idx.resize(vertex_count);
    std::iota(idx.begin(), idx.end(), 0u);
  }
  return idx;
}

// The vertices that indices use (kept, in vertex order) and the indices into them (local): what
// the refiner takes, so that vertices no element uses neither refine nor count.
struct UsedVertices {
  std::vector<std::uint32_t> kept, local;
};
inline UsedVertices used_vertices(std::span<const std::uint32_t> idx, std::size_t vertex_count) {
  UsedVertices used;
  std::vector<std::uint32_t> remap(vertex_count, UINT32_MAX);
  for (const std::uint32_t i : idx) remap[i] = 0;
  for (std::uint32_t i = 0; i < vertex_count; ++i)
    if (remap[i] == 0) remap[i] = std::uint32_t(used.kept.size()), used.kept.push_back(i);
  used.local.resize(idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i) used.local[i] = remap[idx[i]];
  return used;
}

// Runs a refiner call, its errors placed at `where` of the converted file (the refiner knows
// neither).
template <class Refinement>
auto placed_at(const Converter& c, const std::string& where, Refinement&& refinement) {
  try {
    return refinement();
  } catch (const Error& e) {
    throw Error(e.kind(), {c.file, where}, e.what(), e.limit());
  }
}

class UnitConverter {
 public:
  UnitConverter(Converter& c, const MeshUnit& u) : c_(c), u_(u) {
    const double det = u.bake.a.determinant();
    flip_ = det < 0;
    identity_ = u.bake.is_identity();
    normal_map_ = u.bake.a.cofactor();
    if (det < 0)
      for (auto& row : normal_map_.m)
        for (double& v : row) v = -v;
  }

  // The three phases of convert_meshes: prepare (bake, repair, gather what refines; changes the
  // scene), refine (refinement and attribute interpolation; reads the scene only, so units run
  // in parallel), finish (the results into the scene, lines, certification, porting). A phase
  // that fails keeps its error for finish, which throws it in unit order.
  void prepare();
  void refine(std::size_t max_triangles);
  void finish();
  std::size_t triangles_in() const { return triangles_in_; }

 private:
  // A triangle primitive to refine: its vertices that triangles use, and indices into them.
  struct Input {
    std::size_t prim;
    std::vector<std::uint32_t> kept, indices;
    std::vector<Vec3> positions;
  };
  // prepare.cpp
  void prepare_primitives();
  void gather_triangles();
  int bake(int acc, Role role, int base, const std::string& where);
  void repair_directions(tinygltf::Primitive& p, const std::string& where);
  // refine.cpp
  void refine_morph_targets_of_unit();
  void refine_skinned_poses_of_unit();
  template <typename Posed>
  bool refine_pose(const std::string& pose, const Posed& posed, double& deviation);
  void refine_lines_of(std::size_t prim);
  VertexData interpolate(std::size_t prim, std::span<const std::uint32_t> kept,
                         std::span<const VertexRecipe> recipes,
                         std::span<const Vec3> new_positions) const;
  // finish.cpp
  void apply_refinement();
  void certify(std::size_t prim);
  void store(std::size_t prim, VertexData out, std::vector<std::uint32_t> indices);

  // The refiner's limits for this conversion, with `reserved` triangles counted elsewhere.
  RefineParams refine_params(std::size_t reserved) const {
    RefineParams params;
    params.geometry = c_.g;
    params.radius = c_.radius;
    params.tolerance = c_.tolerance;
    params.max_edge = c_.max_edge;
    params.max_triangles =
        c_.options.max_triangles > reserved ? c_.options.max_triangles - reserved : 0;
    return params;
  }
  std::size_t vertex_count(const tinygltf::Primitive& p) const {
    return c_.scene.accessor(p.attributes.at("POSITION")).count;
  }
  std::string mesh_name() const { return "meshes[" + std::to_string(u_.mesh) + "]"; }

  Converter& c_;
  const MeshUnit& u_;
  bool flip_ = false, identity_ = true;
  Mat3 normal_map_;
  std::map<std::tuple<int, Role, int>, int> baked_;
  std::vector<char> active_;  // primitives with POSITION
  std::size_t triangles_in_ = 0;
  std::vector<Input> inputs_;
  RefineResult result_;
  std::vector<VertexData> interpolated_;  // per input with new vertices
  std::exception_ptr error_;
  // Warnings of prepare, given out by finish (in the order of a unit converted alone).
  bool holding_ = false;
  std::vector<std::string> held_;
  void warn(const std::string& what) {
    if (holding_)
      held_.push_back(what);
    else
      c_.warn(what);
  }
};

}  // namespace curvify::convert_detail
