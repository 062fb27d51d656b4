#include "curvify/json_value.h"

namespace curvify {

using nlohmann::json;

json value_to_json(const tinygltf::Value& v) {
  switch (v.Type()) {
    case tinygltf::REAL_TYPE:
      return json(v.Get<double>());
    case tinygltf::INT_TYPE:
      return json(v.Get<int>());
    case tinygltf::BOOL_TYPE:
      return json(v.Get<bool>());
    case tinygltf::STRING_TYPE:
      return json(v.Get<std::string>());
    case tinygltf::ARRAY_TYPE: {
      json out = json::array();
      for (std::size_t i = 0; i < v.ArrayLen(); ++i) {
        const auto& e = v.Get(int(i));
        if (e.Type() != tinygltf::NULL_TYPE) out.push_back(value_to_json(e));
      }
      return out;
    }
    case tinygltf::OBJECT_TYPE: {
      json out = json::object();
      for (const auto& [key, e] : v.Get<tinygltf::Value::Object>())
        if (e.Type() != tinygltf::NULL_TYPE) out[key] = value_to_json(e);
      return out;
    }
    default:
      return json();
  }
}

}  // namespace curvify
