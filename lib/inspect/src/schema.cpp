#include "schema.h"

#include <cctype>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "curvify/curved_space.h"
#include "curvify/json_value.h"

namespace curvify::inspect_detail {

extern const char kCurvedSpaceSchema[];  // schema_text.cpp, generated from the docs' file

namespace {

// The schema's $defs entry `kind` as a schema of its own (the whole document, its root $ref
// pointing there, so that references between entries resolve), parsed once.
const valijson::Schema& schema_for(const std::string& kind) {
  static const nlohmann::json document = nlohmann::json::parse(kCurvedSpaceSchema);
  static std::map<std::string, std::unique_ptr<valijson::Schema>> parsed;
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  auto& slot = parsed[kind];
  if (!slot) {
    nlohmann::json entry = document;
    entry["$ref"] = "#/$defs/" + kind;
    slot = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(entry);
    parser.populateSchema(adapter, *slot);
  }
  return *slot;
}

class SchemaCheck {
 public:
  SchemaCheck() {
    result_.name = "schema";
    result_.description =
        "the extension's objects and the 4D attributes validate against "
        "docs/curved_space.schema.json";
  }
  void validate(const std::string& kind, const nlohmann::json& value, const std::string& where) {
    ++result_.checked;
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter adapter(value);
    if (validator.validate(schema_for(kind), adapter, &results)) return;
    ++result_.failures;
    if (!result_.worst.empty()) return;
    valijson::ValidationResults::Error first;
    results.popError(first);
    std::string path = where;
    for (std::size_t i = 1; i < first.context.size(); ++i) {  // context[0] is "<root>"
      const std::string& c = first.context[i];
      path += c.size() > 2 && c.front() == '[' && c[1] != '"' && !std::isdigit(c[1])
                  ? "." + c.substr(1, c.size() - 2)
                  : c;
    }
    result_.worst = path + ": " + first.description;
  }
  InspectCheck finish() {
    result_.passed = result_.failures == 0;
    result_.max_error = double(result_.failures);
    return result_;
  }

 private:
  InspectCheck result_;
};

const tinygltf::Value* extension_of(const tinygltf::ExtensionMap& extensions) {
  const auto it = extensions.find(std::string(curved_space::kExtension));
  return it == extensions.end() ? nullptr : &it->second;
}

}  // namespace

InspectCheck check_extension_schema(const tinygltf::Model& document) {
  SchemaCheck check;
  const std::string ext = "extensions." + std::string(curved_space::kExtension);
  if (const tinygltf::Value* root = extension_of(document.extensions))
    check.validate("root", value_to_json(*root), ext);
  for (std::size_t n = 0; n < document.nodes.size(); ++n)
    if (const tinygltf::Value* v = extension_of(document.nodes[n].extensions))
      check.validate("node", value_to_json(*v), "nodes[" + std::to_string(n) + "]." + ext);
  for (std::size_t m = 0; m < document.meshes.size(); ++m)
    for (std::size_t p = 0; p < document.meshes[m].primitives.size(); ++p) {
      const tinygltf::Primitive& prim = document.meshes[m].primitives[p];
      const std::string at =
          "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
      if (const tinygltf::Value* v = extension_of(prim.extensions))
        check.validate("primitive", value_to_json(*v), at + "." + ext);
      nlohmann::json attributes = nlohmann::json::object();
      for (const auto& [name, accessor] : prim.attributes) attributes[name] = accessor;
      check.validate("attributes", attributes, at + ".attributes");
      for (std::size_t k = 0; k < prim.targets.size(); ++k) {  // version 3: 4D morph deltas
        nlohmann::json target = nlohmann::json::object();
        for (const auto& [name, accessor] : prim.targets[k]) target[name] = accessor;
        check.validate("targetAttributes", target, at + ".targets[" + std::to_string(k) + "]");
      }
    }
  for (std::size_t s = 0; s < document.skins.size(); ++s)  // version 3: curved skins
    if (const tinygltf::Value* v = extension_of(document.skins[s].extensions))
      check.validate("skin", value_to_json(*v), "skins[" + std::to_string(s) + "]." + ext);
  return check.finish();
}

}  // namespace curvify::inspect_detail
