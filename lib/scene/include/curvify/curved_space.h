// The CURVIFY_curved_space glTF extension (docs/format.md) in one place: its name and version,
// the root object, node matrices and primitive frames. The converter writes through it; the
// inspector, the renderer and the viewer read through it.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "curvify/kernel.h"
#include "curvify/scene.h"

namespace curvify {

// How stored coordinates relate to the fallback (docs/format.md, section 5). Object: each mesh is
// ported around its node's origin, nodes become isometries (scale baked into meshes). World:
// world transforms are baked into meshes, everything is ported from the world origin, the
// hierarchy is flattened and per-primitive frames keep coordinates small.
enum class Placement { object, world };

// Names as in the file and on the command line; parse_placement returns nullopt for any other.
std::string_view placement_name(Placement p);  // "object", "world"
std::optional<Placement> parse_placement(std::string_view name);

namespace curved_space {

// The extension's name, as written in extensionsUsed and in every extension object.
inline constexpr std::string_view kExtension = "CURVIFY_curved_space";
// The version of docs/format.md this code writes and the newest it reads (the root's "version";
// a file without it is version 1, whose normals and tangents were parallel-transported).
inline constexpr int kVersion = 2;

// The root object (docs/format.md, section 2).
struct Root {
  Geometry geometry = Geometry::hyperbolic;
  double radius = 1;  // source units, > 0
  Placement placement = Placement::object;
  int version = kVersion;
  std::optional<double> tolerance;  // source units; absent when meshes were not refined
};

// True when the document's root carries the extension.
bool is_curved(const tinygltf::Model& document);

// The root object; nullopt when the document has none. Throws Error, prefixed with `what` (a
// file name) and naming the property, when it is malformed: a geometry, placement or mapping
// this code does not know, a radius that is not a positive number, a version that is not a
// positive integer or is newer than kVersion, a tolerance that is not a number >= 0.
std::optional<Root> read_root(const tinygltf::Model& document, const std::string& what);

// Writes the root object, lists the extension in extensionsUsed and never in extensionsRequired.
void write_root(tinygltf::Model& document, const Root& root);

// A 16-number column-major matrix as a JSON array (no -0.0), and back (nullopt unless it is an
// array of 16 numbers).
tinygltf::Value matrix_value(const Mat4& m);
std::optional<Mat4> matrix_from_value(const tinygltf::Value& v);

// A node's local isometry M (section 3); nullopt when the node has no valid one.
std::optional<Mat4> node_matrix(const tinygltf::Node& node);
void set_node_matrix(tinygltf::Node& node, const Mat4& m);

// A primitive's frame F (section 4); nullopt when it has none (F = I) or it is malformed.
std::optional<Mat4> primitive_frame(const tinygltf::Primitive& primitive);
// Sets the frame, or removes the primitive's extension object for nullopt.
void set_primitive_frame(tinygltf::Primitive& primitive, const std::optional<Mat4>& frame);

}  // namespace curved_space
}  // namespace curvify
