// The refinement of a unit (unit_converter.h): the parallel phase (refine: the unit's triangle
// primitives together, then their attributes interpolated at the new vertices), and the
// refinements finish runs after the base pose's results are stored (morph target and skinned
// poses, lines).
#include <algorithm>
#include <cmath>

#include "skin_poses.h"
#include "unit_converter.h"

namespace curvify::convert_detail {

// max_triangles: the cap as if every other unit kept its input count (so that it does not
// depend on which units finished first); apply_refinement checks the total in unit order.
void UnitConverter::refine(std::size_t max_triangles) {
  if (error_ || inputs_.empty()) return;
  try {
    std::vector<Patch> patches;
    for (const Input& in : inputs_) patches.push_back({in.positions, in.indices});
    RefineParams params = refine_params(0);
    params.max_triangles = max_triangles;
    result_ =
        placed_at(c_, mesh_name(), [&] { return refine_triangles(patches, params, c_.refine); });
    interpolated_.resize(inputs_.size());
    for (std::size_t k = 0; k < inputs_.size(); ++k) {
      const RefinedPatch& rp = result_.patches[k];
      if (!rp.new_vertices.empty())
        interpolated_[k] =
            interpolate(inputs_[k].prim, inputs_[k].kept, rp.new_vertices, rp.new_positions);
    }
  } catch (...) {
    error_ = std::current_exception();
  }
}

VertexData UnitConverter::interpolate(std::size_t prim, std::span<const std::uint32_t> kept,
                                      std::span<const VertexRecipe> recipes,
                                      std::span<const Vec3> new_positions) const {
  const tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  VertexSource in;
  for (const auto& [name, acc] : p.attributes)
    in.attributes.push_back({name, &c_.scene.accessor(acc)});
  for (const auto& target : p.targets) {
    auto& t = in.targets.emplace_back();
    for (const auto& [name, acc] : target) t.push_back({name, &c_.scene.accessor(acc)});
  }
  return interpolate_vertices(in, kept, recipes, new_positions,
                              threads_for(c_.options.threads, kept.size() + recipes.size()));
}

// The tolerance at every morph target at weight 1 (docs/format.md, section 6): after the base
// pose, each target's pose (POSITION + the target's POSITION delta) is refined in turn, all
// triangle primitives of the unit together (shared edges split alike). A split vertex takes the
// midpoint of its parents in both poses, as the refiner's recipe blends them, so the base pose
// stays on its ideal surface and only gains splits.
void UnitConverter::refine_morph_targets_of_unit() {
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  if (c_.refine == Refine::none || c_.g == Geometry::euclidean || !(c_.tolerance > 0)) return;
  std::size_t targets = 0;
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi)
    if (active_[pi] && mode_of(mesh.primitives[pi]) == TINYGLTF_MODE_TRIANGLES)
      targets = std::max(targets, mesh.primitives[pi].targets.size());
  for (std::size_t k = 0; k < targets; ++k) {
    double deviation = 0;
    const std::string pose = mesh_name() + " morph target " + std::to_string(k);
    refine_pose(
        pose,
        [&](const tinygltf::Primitive& p, std::span<const std::uint32_t> kept,
            std::span<const Vec3> base) {
          std::vector<Vec3> posed;
          if (k >= p.targets.size() || !p.targets[k].count("POSITION")) return posed;
          const AccessorData& delta = c_.scene.accessor(p.targets[k].at("POSITION"));
          if (delta.count != vertex_count(p))
            return posed;  // port_morph_targets names the mismatch
          for (std::size_t i = 0; i < kept.size(); ++i)
            posed.push_back(canonical_zero(base[i] + read_vec3(delta, kept[i])));
          return posed;
        },
        deviation);
    c_.record_pose(pose, deviation);
  }
  refine_skinned_poses_of_unit();
}

// The tolerance at the skinned poses (docs/format.md, section 6; skin_poses.h): each pose is
// refined like a morph target's, in rounds until one splits nothing.
void UnitConverter::refine_skinned_poses_of_unit() {
  if (c_.refine == Refine::none || c_.g == Geometry::euclidean || !(c_.tolerance > 0)) return;
  const SkinPoses poses(c_, u_);
  if (poses.size() == 0) return;
  std::vector<double> deviation(poses.size(), 0);
  bool converged = false;
  for (int round = 0; round < kSkinPoseRounds && !converged; ++round) {
    converged = true;
    for (std::size_t k = 0; k < poses.size(); ++k)
      converged &= !refine_pose(
          poses.name(k),
          [&](const tinygltf::Primitive& p, std::span<const std::uint32_t> kept,
              std::span<const Vec3> base) {
            return poses.posed(k, SkinPoses::influences(c_.scene, p, kept), base);
          },
          deviation[k]);
  }
  if (!converged)
    warn(mesh_name() + ": the skinned poses still split after " + std::to_string(kSkinPoseRounds) +
         " rounds; the tolerance may not hold in every pose");
  for (std::size_t k = 0; k < poses.size(); ++k) c_.record_pose(poses.name(k), deviation[k]);
}

// Refines the unit's triangle primitives in one pose: `posed(p, kept, base)` gives the posed
// positions of the vertices `kept` of primitive p (base: their positions now), or nothing for a
// primitive the pose leaves out. New vertices take the base positions their recipes blend.
// Returns whether vertices were added; `deviation` receives the pose's largest deviation.
template <typename Posed>
bool UnitConverter::refine_pose(const std::string& pose, const Posed& posed, double& deviation) {
  tinygltf::Mesh& mesh = c_.doc.meshes[u_.mesh];
  struct PoseInput {
    std::size_t prim;
    std::vector<std::uint32_t> kept, indices;
    std::vector<Vec3> base, posed;
  };
  std::vector<PoseInput> inputs;
  std::size_t triangles_before = 0;
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    tinygltf::Primitive& p = mesh.primitives[pi];
    if (!active_[pi] || mode_of(p) != TINYGLTF_MODE_TRIANGLES) continue;
    const std::string where = prim_name(u_.mesh, pi);
    const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
    PoseInput in;
    in.prim = pi;
    const std::vector<std::uint32_t> idx = indices_of(c_, p, pos.count, where);
    UsedVertices used = used_vertices(idx, pos.count);
    in.kept = std::move(used.kept), in.indices = std::move(used.local);
    for (const std::uint32_t v : in.kept) in.base.push_back(read_vec3(pos, v));
    in.posed = posed(p, std::span<const std::uint32_t>(in.kept), std::span<const Vec3>(in.base));
    if (in.posed.size() != in.base.size()) continue;
    triangles_before += idx.size() / 3;
    inputs.push_back(std::move(in));
  }
  deviation = -1;  // no pose here
  if (inputs.empty()) return false;
  std::vector<Patch> patches;
  for (const PoseInput& in : inputs) patches.push_back({in.posed, in.indices});
  const RefineParams params =
      refine_params(c_.committed_triangles + c_.pending_triangles - triangles_before);
  RefineResult r =
      placed_at(c_, pose, [&] { return refine_triangles(patches, params, c_.refine); });
  deviation = r.max_deviation;
  bool split = false;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    RefinedPatch& rp = r.patches[j];
    c_.committed_triangles += rp.indices.size() / 3;
    c_.committed_triangles -= inputs[j].indices.size() / 3;
    if (rp.new_vertices.empty()) continue;
    split = true;
    // The base positions of the new vertices, by the same recipes.
    std::vector<Vec3> base = inputs[j].base;
    for (const VertexRecipe& v : rp.new_vertices)
      base.push_back(
          blend_position(base[v.parent[0]], base[v.parent[1]], base[v.parent[2]], v.w1, v.w2));
    const std::span<const Vec3> new_base(base.data() + inputs[j].base.size(),
                                         rp.new_vertices.size());
    store(inputs[j].prim, interpolate(inputs[j].prim, inputs[j].kept, rp.new_vertices, new_base),
          std::move(rp.indices));
    rp = {};
  }
  return split;
}

void UnitConverter::refine_lines_of(std::size_t prim) {
  tinygltf::Primitive& p = c_.doc.meshes[u_.mesh].primitives[prim];
  if (c_.refine == Refine::none || (c_.g == Geometry::euclidean && !std::isfinite(c_.max_edge)))
    return;
  const std::string where = prim_name(u_.mesh, prim);
  const std::size_t count = vertex_count(p);
  const std::vector<std::uint32_t> idx = indices_of(c_, p, count, where);
  const UsedVertices used = used_vertices(idx, count);
  const AccessorData& pos = c_.scene.accessor(p.attributes.at("POSITION"));
  std::vector<Vec3> positions;
  for (const std::uint32_t v : used.kept) positions.push_back(canonical_zero(read_vec3(pos, v)));
  RefinedLines r = placed_at(c_, where, [&] {
    return refine_lines(positions, used.local, mode_of(p), refine_params(0), c_.refine);
  });
  if (r.new_vertices.empty()) return;
  store(prim, interpolate(prim, used.kept, r.new_vertices, r.new_positions), std::move(r.indices));
}

}  // namespace curvify::convert_detail
