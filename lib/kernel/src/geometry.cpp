// Geometry names and curvature signs.
#include "curvify/kernel.h"

namespace curvify {

double curvature_sign(Geometry g) {
  switch (g) {
    case Geometry::elliptic:
    case Geometry::spherical:
      return 1.0;
    case Geometry::hyperbolic:
      return -1.0;
    case Geometry::euclidean:
      break;
  }
  return 0.0;
}

std::string_view geometry_name(Geometry g) {
  switch (g) {
    case Geometry::euclidean:
      return "euclidean";
    case Geometry::elliptic:
      return "elliptic";
    case Geometry::spherical:
      return "spherical";
    case Geometry::hyperbolic:
      return "hyperbolic";
  }
  return "euclidean";
}

std::optional<Geometry> parse_geometry(std::string_view name) {
  for (Geometry g :
       {Geometry::euclidean, Geometry::elliptic, Geometry::spherical, Geometry::hyperbolic}) {
    if (name == geometry_name(g)) return g;
  }
  return std::nullopt;
}

}  // namespace curvify
