// What the placement stage's files share: placement.cpp (node placement) with skins.cpp and
// animations.cpp, which adjust skins and animations to the placed nodes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "converter.h"

namespace curvify::convert_detail {

// "nodes[3] 'name'" (the name when there is one), for messages.
std::string node_name(const tinygltf::Model& doc, int i);

// Key for deduplicating meshes and skins (and animation samplers) by their bake (bitwise).
std::array<double, 12> bake_key(const Affine& a);

// Float data the converter writes (inverse bind matrices, animation keys): a finite source can
// exceed float's range once node transforms are baked in; stop rather than write infinities.
// `where` names the data, and the failing element's index follows it.
void require_finite(const Converter& c, const std::vector<float>& values, int per_element,
                    const std::string& where);

}  // namespace curvify::convert_detail
