// GPU order of what the converter writes (docs/cli.md, --no-gpu-order): every triangle primitive
// gets meshoptimizer's vertex-cache order of its triangles (the vertices keep their order:
// gpu_order.cpp says why). Drawing, geometry and the certified deviation are unchanged.
#pragma once

#include "converter.h"

namespace curvify::convert_detail {

// Reorders the triangle primitives of c.doc in place (after remove_unused_accessors, so that
// reference counts are final). A primitive whose index accessor a primitive of another mode
// shares keeps its order.
void order_for_gpu(Converter& c);

}  // namespace curvify::convert_detail
