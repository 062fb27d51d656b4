// Skins after placement: each skinned mesh unit gets a skin whose inverse bind matrices undo
// the bake of its mesh and the change of its joints' world transforms, so that the Euclidean
// fallback deforms as before (a skin shared by units of different bakes is copied). The curved
// mesh is ported in its bind pose.
#include <map>
#include <string>

#include "placement.h"

namespace curvify::convert_detail {

void convert_skins(Converter& c) {
  auto& doc = c.doc;
  std::map<std::pair<int, std::array<double, 12>>, int> done;
  std::vector<char> skin_used(doc.skins.size(), 0);
  for (const MeshUnit& u : c.units) {
    for (const int node : u.nodes) {
      const int s = doc.nodes[node].skin;
      if (s < 0) continue;
      if (std::size_t(s) >= doc.skins.size())
        c.fail(node_name(doc, node) + ": skin " + std::to_string(s) + " is out of range");
      const auto key = std::make_pair(s, bake_key(u.bake));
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
               "left unchanged (the fallback may deform differently)");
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
    }
  }
  for (std::size_t s = 0; s < skin_used.size(); ++s)
    if (skin_used[s])
      c.warn("skins[" + std::to_string(s) +
             "]: the skinned mesh is ported in its bind pose; skinning applies to the Euclidean "
             "fallback only");
}

}  // namespace curvify::convert_detail
