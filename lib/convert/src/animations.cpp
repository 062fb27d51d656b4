// Animations after placement: channels of nodes that world placement flattened are removed;
// under object placement translation keys are mapped by the parent's bake and scale keys lose
// the baked scale (in new samplers, as the old ones may serve other channels); then samplers
// no channel uses and animations without channels go.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "placement.h"

namespace curvify::convert_detail {

namespace {

bool is_multiple_of_identity(const Mat3& m) {
  const double s = m.m[0][0];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(m.m[i][j] - (i == j ? s : 0.0)) > 1e-12 * std::max(1.0, std::abs(s)))
        return false;
  return true;
}

// Drops samplers no channel uses and animations left without channels; their accessors are
// marked replaced (removed unless something else uses them).
void remove_unused_samplers_and_empty_animations(Converter& c) {
  auto& doc = c.doc;
  std::vector<tinygltf::Animation> animations;
  for (auto& anim : doc.animations) {
    if (anim.channels.empty()) {
      for (const auto& s : anim.samplers) c.replaced.insert(s.input), c.replaced.insert(s.output);
      continue;
    }
    std::vector<int> remap(anim.samplers.size(), -1);
    std::vector<tinygltf::AnimationSampler> samplers;
    for (auto& ch : anim.channels) {
      if (remap[ch.sampler] < 0) {
        remap[ch.sampler] = int(samplers.size());
        samplers.push_back(anim.samplers[ch.sampler]);
      }
      ch.sampler = remap[ch.sampler];
    }
    for (std::size_t s = 0; s < anim.samplers.size(); ++s)
      if (remap[s] < 0)
        c.replaced.insert(anim.samplers[s].input), c.replaced.insert(anim.samplers[s].output);
    anim.samplers = std::move(samplers);
    animations.push_back(std::move(anim));
  }
  doc.animations = std::move(animations);
}

}  // namespace

void convert_animations(Converter& c) {
  auto& doc = c.doc;
  for (std::size_t ai = 0; ai < doc.animations.size(); ++ai) {
    tinygltf::Animation& anim = doc.animations[ai];
    const std::string where = "animations[" + std::to_string(ai) + "]";
    std::size_t dropped = 0, scaled = 0, sheared = 0;
    std::vector<tinygltf::AnimationChannel> kept;
    std::map<std::pair<int, std::array<double, 12>>, int> sampler_for;
    for (auto& ch : anim.channels) {
      if (ch.target_node < 0 || std::size_t(ch.target_node) >= c.nodes.size() || ch.sampler < 0 ||
          std::size_t(ch.sampler) >= anim.samplers.size())
        c.fail(where + ": a channel's node or sampler is out of range");
      const NodePlacement& np = c.nodes[ch.target_node];
      if (ch.target_path == "weights") {
        kept.push_back(ch);
        continue;
      }
      if (np.flattened) {
        ++dropped;
        for (const int acc : {anim.samplers[ch.sampler].input, anim.samplers[ch.sampler].output})
          if (acc >= 0) c.replaced.insert(acc);
        continue;
      }
      // Object placement: the new translation is B_parent t; scale keys lose the baked scale.
      Affine map;
      bool transform = false;
      if (ch.target_path == "translation" && !np.parent_bake.is_identity()) {
        map.a = np.parent_bake;
        transform = true;
      } else if (ch.target_path == "rotation" && !is_multiple_of_identity(np.parent_bake)) {
        ++sheared;
      } else if (ch.target_path == "scale") {
        ++scaled;
        const Vec3 s = np.static_scale;
        if (!(s == Vec3{1, 1, 1})) {
          map.a = Mat3::diagonal(
              {s.x != 0 ? 1 / s.x : 1, s.y != 0 ? 1 / s.y : 1, s.z != 0 ? 1 / s.z : 1});
          transform = true;
        }
      }
      if (transform) {
        const auto key = std::make_pair(ch.sampler, bake_key(map));
        auto it = sampler_for.find(key);
        if (it == sampler_for.end()) {
          tinygltf::AnimationSampler sampler = anim.samplers[ch.sampler];
          const AccessorData& in = c.scene.accessor(sampler.output);
          if (in.components() != 3)
            c.fail(where + ": a " + ch.target_path + " sampler output is not VEC3");
          std::vector<float> values(in.count * 3);
          for (std::size_t k = 0; k < in.count; ++k) {
            const Vec3 v = map.a * Vec3{in.get(k, 0), in.get(k, 1), in.get(k, 2)};
            values[k * 3] = float(v.x);
            values[k * 3 + 1] = float(v.y);
            values[k * 3 + 2] = float(v.z);
          }
          require_finite(c, values, 3, where + ": " + ch.target_path + " key");
          // A new sampler (the old one may serve other channels; unused ones go below).
          sampler.output = c.replace_accessor(
              sampler.output, AccessorData::from_floats(TINYGLTF_TYPE_VEC3, values));
          anim.samplers.push_back(sampler);
          const int index = int(anim.samplers.size() - 1);
          it = sampler_for.emplace(key, index).first;
        }
        ch.sampler = it->second;
      }
      kept.push_back(ch);
    }
    anim.channels = std::move(kept);
    if (dropped)
      c.warn(where + ": " + std::to_string(dropped) +
             " translation/rotation/scale channels removed: world placement flattens and bakes "
             "the nodes they move (use object placement to keep them)");
    if (scaled)
      c.warn(where + ": " + std::to_string(scaled) +
             " scale channels kept for the Euclidean fallback only: scale is not an isometry");
    if (sheared)
      c.warn(where + ": " + std::to_string(sheared) +
             " rotation channels under a non-uniformly scaled parent: the fallback is exact only "
             "in the rest pose");
  }
  remove_unused_samplers_and_empty_animations(c);
}

}  // namespace curvify::convert_detail
