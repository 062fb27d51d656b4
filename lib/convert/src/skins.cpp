// Skins after placement: each skinned mesh unit gets a skin whose inverse bind matrices undo
// the bake of its mesh and the change of its joints' world transforms, so that the Euclidean
// fallback deforms as before, and curved inverse bind matrices B_j = C_j(bind)^-1 C_N
// (docs/format.md, section 8.1), so that the curved mesh deforms with its joints' isometries. A
// skin shared by units of different bakes, or by nodes of different curved placements, is
// copied.
#include <map>
#include <string>
#include <tuple>

#include "curvify/curved_space.h"
#include "placement.h"

namespace curvify::convert_detail {

namespace {

std::array<double, 16> matrix_key(const Isometry& m) {
  return m.m.m;
}

// The curved inverse bind matrices of a skin (section 8.1) from its fallback inverse bind
// matrices `ibm` (after placement, in double) for the mesh node `node`; false (and no change)
// when a bind pose is singular.
bool curved_inverse_bind(const Converter& c, const tinygltf::Skin& skin,
                         const std::vector<Affine>& ibm, int node, std::vector<Mat4>& out) {
  const std::size_t joints = skin.joints.size();
  std::vector<Affine> bind(joints);  // G_j = W_N IBM_j^-1, the Euclidean bind pose
  for (std::size_t j = 0; j < joints; ++j) {
    Affine inv;
    if (!invert(ibm[j], inv)) return false;
    bind[j] = c.nodes[node].new_world * inv;
  }
  // Joints parents first, so that a joint parent's curved bind pose is known.
  std::vector<int> rank(c.doc.nodes.size(), -1), joint_of(c.doc.nodes.size(), -1);
  for (std::size_t k = 0; k < c.order.size(); ++k) rank[c.order[k]] = int(k);
  std::vector<std::size_t> by_rank(joints);
  for (std::size_t j = 0; j < joints; ++j) by_rank[j] = j, joint_of[skin.joints[j]] = int(j);
  std::stable_sort(by_rank.begin(), by_rank.end(), [&](std::size_t a, std::size_t b) {
    return rank[skin.joints[a]] < rank[skin.joints[b]];
  });
  std::vector<Isometry> curved_bind(joints);
  for (const std::size_t j : by_rank) {
    const int q = c.parent[skin.joints[j]];
    Affine e;    // E_q: the Euclidean pose the bind local is taken against
    Isometry k;  // K_q: its curved pose
    if (q >= 0 && joint_of[q] >= 0) {
      e = bind[joint_of[q]], k = curved_bind[joint_of[q]];
    } else if (q >= 0) {
      e = c.nodes[q].new_world, k = c.curved_world[q];
    }
    Affine e_inv;
    if (!invert(e, e_inv)) return false;
    const Affine local = e_inv * bind[j];
    curved_bind[j] =
        k * node_isometry(c.g, local.t, quaternion_of(polar_rotation(local.a)), c.radius);
  }
  out.resize(joints);
  for (std::size_t j = 0; j < joints; ++j)
    out[j] = (inverse(c.g, curved_bind[j]) * c.curved_world[node]).m;
  return true;
}

}  // namespace

void convert_skins(Converter& c) {
  auto& doc = c.doc;
  std::map<std::tuple<int, std::array<double, 12>, std::array<double, 16>>, int> done;
  std::vector<char> skin_used(doc.skins.size(), 0);
  for (const MeshUnit& u : c.units) {
    for (const int node : u.nodes) {
      const int s = doc.nodes[node].skin;
      if (s < 0) continue;
      if (std::size_t(s) >= doc.skins.size())
        c.fail(node_name(doc, node) + ": skin " + std::to_string(s) + " is out of range");
      const auto key = std::make_tuple(s, bake_key(u.bake), matrix_key(c.curved_world[node]));
      if (auto it = done.find(key); it != done.end()) {
        doc.nodes[node].skin = it->second;
        continue;
      }
      int target = s;
      if (skin_used[s]) {
        doc.skins.push_back(doc.skins[s]);
        target = int(doc.skins.size() - 1);
      }
      skin_used[s] = 1;
      done.emplace(key, target);
      doc.nodes[node].skin = target;
      const std::string where = "skins[" + std::to_string(s) + "]";
      tinygltf::Skin& skin = doc.skins[target];
      Affine unbake;
      if (!invert(u.bake, unbake)) {
        c.warn(where +
               ": the baked transform of its mesh is singular; inverse bind matrices "
               "left unchanged (the fallback may deform differently) and no curved skin written "
               "(the curved mesh stays in its stored pose)");
        continue;
      }
      const std::size_t joints = skin.joints.size();
      std::vector<float> values(joints * 16);
      const AccessorData* ibm =
          skin.inverseBindMatrices >= 0 ? &c.scene.accessor(skin.inverseBindMatrices) : nullptr;
      if (ibm && ibm->count < joints)
        c.fail(where + ": inverseBindMatrices has " + std::to_string(ibm->count) +
               " matrices for " + std::to_string(joints) + " joints");
      bool changed = false;
      std::vector<Affine> adjusted_all(joints);
      for (std::size_t j = 0; j < joints; ++j) {
        const int jn = skin.joints[j];
        if (jn < 0 || std::size_t(jn) >= c.nodes.size())
          c.fail(where + ": joint " + std::to_string(jn) + " is out of range");
        Mat4 m = Mat4::identity();
        if (ibm)
          for (int k = 0; k < 16; ++k) m.m[k] = ibm->get(j, k);
        Affine new_world_inv;
        invert(c.nodes[jn].new_world, new_world_inv);  // rigid: always invertible
        const Affine adjusted = new_world_inv * c.world[jn] * Affine::from_mat4(m) * unbake;
        adjusted_all[j] = adjusted;
        const Mat4 out = adjusted.to_mat4();
        for (int k = 0; k < 16; ++k) {
          values[j * 16 + k] = float(out.m[k]);
          if (values[j * 16 + k] != float(m.m[k])) changed = true;
        }
      }
      require_finite(c, values, 16, where + ": inverse bind matrix");
      if (changed)
        skin.inverseBindMatrices = c.replace_accessor(
            skin.inverseBindMatrices, AccessorData::from_floats(TINYGLTF_TYPE_MAT4, values),
            "inverseBindMatrices");
      std::vector<Mat4> curved;
      if (curved_inverse_bind(c, skin, adjusted_all, node, curved))
        curved_space::set_skin_inverse_bind_matrices(skin, curved);
      else
        c.warn(where +
               ": a joint's bind pose is singular; no curved skin written (the curved mesh "
               "stays in its stored pose)");
    }
  }
}

}  // namespace curvify::convert_detail
