// The CURVIFY_curved_space glTF extension (docs/format.md) in one place: its name and version,
// the root object, node matrices and primitive frames. The converter writes through it; the
// inspector, the renderer and the viewer read through it.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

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
// The newest version of docs/format.md this code reads and writes (the root's "version"; a file
// without it is version 1, whose normals and tangents were parallel-transported). Version 3
// adds curved skins and 4D morph targets (sections 4 and 8).
inline constexpr int kVersion = 3;
// The version a writer states for a file with neither curved skins nor 4D morph targets: such a
// file means the same under versions 2 and 3, so readers of version 2 keep reading it.
inline constexpr int kStaticVersion = 2;
// The primitive attributes that carry the 4D data (section 4); char arrays, so that they look
// up tinygltf's attribute maps as they are.
inline constexpr char kPosition4D[] = "_POSITION4D";
inline constexpr char kNormal4D[] = "_NORMAL4D";
inline constexpr char kTangent4D[] = "_TANGENT4D";
inline constexpr std::array<std::string_view, 3> kAttributes = {kPosition4D, kNormal4D, kTangent4D};

// The primitive attributes that carry each morph target's 4D deltas (section 4, version 3).
inline constexpr std::array<std::string_view, 3> kTargetAttributes = kAttributes;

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

// A skin's curved inverse bind matrices B_j (section 8, version 3), one isometry per joint;
// nullopt when the skin has none. Throws Error, prefixed with `what` (e.g. "f.glb: skins[2]"),
// when they are malformed: not an array of 16-number arrays, one per joint.
std::optional<std::vector<Mat4>> skin_inverse_bind_matrices(const tinygltf::Skin& skin,
                                                            const std::string& what);
void set_skin_inverse_bind_matrices(tinygltf::Skin& skin, std::span<const Mat4> matrices);

// The 4D morph delta of a target point pk at the base point p0 (section 4, version 3):
// pk / (L <p0, pk>) - p0, tangent at p0, with project_to_geometry(p0 + delta) = pk; Euclidean
// pk - p0. nullopt where L <p0, pk> is not positive (elliptic and spherical: pk a quarter turn
// or more away, where no delta at p0 reaches it).
std::optional<Vec4> morph_position_delta(Geometry g, const Vec4& p0, const Vec4& pk);

// Posing (docs/format.md, sections 3, 5, 4.1 and 8.1) at `time` seconds, glTF's sampling rules
// (linear with slerp for rotations, step, cubic spline; clamped to each sampler's keys).
// The local isometry of every node: for nodes that translation or rotation channels move,
// T(exp(t / R)) Rot(r) of their sampled values; otherwise the stored matrix, or for a node
// without one (warned) the object rule of its fallback translation and rotation. Scale
// channels are ignored (warned).
std::vector<Mat4> posed_local_matrices(const Scene& scene, const Root& root, double time,
                                       const WarningSink& warn = {});
// The curved world matrix of every node: world = parent * local.
std::vector<Mat4> posed_world_matrices(const Scene& scene, const Root& root, double time,
                                       const WarningSink& warn = {});
// The morph weights of a node at `time`: its weights channel, else node.weights, else the
// mesh's weights (empty when it has none).
std::vector<double> morph_weights(const Scene& scene, int node, double time);
// The skin matrix S = sum_k weights[k] C_j B_j, j = joints[k], from the joints' curved world
// matrices and curved inverse bind matrices (indexed by joint); section 8.1.
Mat4 skin_matrix(std::span<const Mat4> joint_worlds, std::span<const Mat4> inverse_binds,
                 std::span<const int> joints, std::span<const double> weights);

// Turns a curved document into its Euclidean fallback (section 5): removes every extension
// object, the extension from extensionsUsed and extensionsRequired, and the kAttributes (of
// primitives and of their morph targets). The
// accessors those attributes named stay (unreferenced), so accessor indices keep their meaning.
void remove(tinygltf::Model& document);

}  // namespace curved_space
}  // namespace curvify
