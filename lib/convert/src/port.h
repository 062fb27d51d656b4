// Porting a primitive (docs/format.md, sections 4 and 5): _POSITION4D by the exponential map
// (Eq. 29), _NORMAL4D and _TANGENT4D by its differential (the kernel's surface_normal and
// surface_tangent: the normal of the ported surface, not Eq. 30's transport), in double, stored
// as float; a frame F = T(exp(c / R)) around the primitive's bounding-box centre c keeps the
// stored coordinates small where that matters (always in world placement).
#pragma once

#include "converter.h"

namespace curvify::convert_detail {

void port_primitive(Converter& c, const MeshUnit& u, int prim);
// The 4D deltas of the primitive's morph targets (morphs.cpp, docs/format.md section 4.1); after
// port_primitive.
void port_morph_targets(Converter& c, const MeshUnit& u, int prim);

}  // namespace curvify::convert_detail
