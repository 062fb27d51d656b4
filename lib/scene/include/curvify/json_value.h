// A tinygltf::Value as JSON: what the glTF writer emits for changed extras and extensions, and
// what the inspector validates against the extension's schema.
#pragma once

#include <nlohmann/json.hpp>

#include "curvify/scene.h"

namespace curvify {

// Null elements and members are left out (tinygltf's parser never keeps them either).
nlohmann::json value_to_json(const tinygltf::Value& value);

}  // namespace curvify
