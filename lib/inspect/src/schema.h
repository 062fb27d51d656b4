// The extension's JSON against its schema (docs/curved_space.schema.json, compiled into the
// library): the root object, every node's and primitive's extension object and every
// primitive's attributes, each by its $defs entry (valijson, JSON Schema draft 7 rules).
#pragma once

#include "curvify/inspect.h"

namespace curvify::inspect_detail {

// The check "schema": one element per object validated; the first failure is the worst, with
// the object and the schema's message ("nodes[3].extensions.CURVIFY_curved_space.matrix: Array
// should contain no fewer than 16 elements.").
InspectCheck check_extension_schema(const tinygltf::Model& document);

}  // namespace curvify::inspect_detail
