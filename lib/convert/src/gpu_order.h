// GPU order of what the converter writes (docs/cli.md, --no-gpu-order): every triangle primitive
// gets meshoptimizer's vertex-cache order of its triangles, then its vertices in first-use order
// (vertex fetch), applied to every attribute and morph target, the 4D ones included. Drawing,
// geometry and the certified deviation are unchanged; only the order of triangles and vertices.
#pragma once

#include "converter.h"

namespace curvify::convert_detail {

// Reorders the triangle primitives of c.doc in place (after remove_unused_accessors, so that
// reference counts are final). A primitive whose index accessor another one shares keeps its
// order; one whose vertex accessors are shared gets the triangle order only.
void order_for_gpu(Converter& c);

}  // namespace curvify::convert_detail
