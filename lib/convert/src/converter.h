// The state of one convert_scene call, shared by its stages (convert.cpp runs them in order).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "convert_internal.h"

namespace curvify::convert_detail {

// One mesh as placed: a mesh index (after duplication) and the Euclidean map baked into its
// vertices (object placement: the node's scale/shear, linear; world: the node's world matrix).
struct MeshUnit {
  int mesh = -1;
  Affine bake;
  std::vector<int> nodes;  // nodes that draw this unit
};

struct NodePlacement {
  Vec3 translation;  // new fallback TRS (no scale)
  Quat rotation;
  Affine new_world;  // the new fallback world matrix (rigid)
  Mat3 parent_bake;  // object placement: the bake B of the parent (translation keys map by it)
  Vec3 static_scale{1, 1, 1};  // the scale that was baked (TRS nodes), for scale channels
  bool flattened = false;      // world placement
};

struct Converter {
  Converter(Scene& s, const ConvertOptions& o);

  Scene& scene;
  tinygltf::Model& doc;
  const ConvertOptions& options;
  Geometry g;
  Placement placement;
  Refine refine;
  double radius = 1;
  double tolerance = 0;  // source units; 0: no refinement
  double max_edge = INFINITY;
  std::string file;  // scene.source, for messages
  std::size_t warnings = 0;
  // Triangle cap bookkeeping: output of units done, input of units still to do.
  std::size_t committed_triangles = 0, pending_triangles = 0;
  std::optional<double> max_deviation;
  // The tolerance over poses (morph targets, skinned poses): the worst pose and its deviation.
  std::string worst_pose;
  std::optional<double> worst_pose_deviation;
  void record_pose(const std::string& pose, double deviation) {
    if (deviation >= 0 && (!worst_pose_deviation || deviation > *worst_pose_deviation))
      worst_pose = pose, worst_pose_deviation = deviation;
  }
  double max_curved_distance = 0;

  // Euclidean source transforms, per node.
  std::vector<int> parent;
  std::vector<Affine> local, world;
  std::vector<int> order;  // nodes, parents before children
  // Results of placement.
  std::vector<NodePlacement> nodes;
  std::vector<MeshUnit> units;
  // Curved world isometry of every node (after fit_radius).
  std::vector<Isometry> curved_world;
  // Ported data per (POSITION, NORMAL, TANGENT) accessor triple, shared by primitives.
  struct Ported {
    int position4d = -1, normal4d = -1, tangent4d = -1;
    std::optional<Isometry> frame;
  };
  std::map<std::tuple<int, int, int>, Ported> ported;
  std::set<std::pair<int, int>> measured;  // (_POSITION4D accessor, node) already measured
  // Accessors replaced by new ones (removed at the end if nothing else uses them).
  std::set<int> replaced;
  // Scene extent (source units): world bounding box and farthest vertex from the origin.
  Vec3 box_min{INFINITY, INFINITY, INFINITY}, box_max{-INFINITY, -INFINITY, -INFINITY};
  double farthest = 0;

  void warn(const std::string& what);
  [[noreturn]] void fail(const std::string& what) const;
  std::string prefix() const { return file.empty() ? std::string() : file + ": "; }

  // The node's curved local isometry from its (new) fallback TRS: T(exp(t / R)) Rot(r).
  Isometry node_matrix(int node) const;
  // Adds an accessor for new data and records `old` (>= 0) as replaced.
  int replace_accessor(int old, AccessorData data, const std::string& name = {});
};

// Every accessor reference we know of, for counting and for renumbering.
template <typename F>
void for_each_accessor_reference(tinygltf::Model& doc, F&& f) {
  for (auto& mesh : doc.meshes)
    for (auto& p : mesh.primitives) {
      for (auto& [name, acc] : p.attributes) f(acc);
      for (auto& t : p.targets)
        for (auto& [name, acc] : t) f(acc);
      if (p.indices >= 0) f(p.indices);
    }
  for (auto& skin : doc.skins)
    if (skin.inverseBindMatrices >= 0) f(skin.inverseBindMatrices);
  for (auto& a : doc.animations)
    for (auto& s : a.samplers) {
      if (s.input >= 0) f(s.input);
      if (s.output >= 0) f(s.output);
    }
}

// Stages.
void expand_instancing(Converter& c);
void compute_transforms(Converter& c);
void place_nodes(Converter& c);                 // object or world: node TRS, units, duplication
void fit_radius(Converter& c);                  // radius from options (fit or given)
void compute_curved_world(Converter& c);        // extras.cpp
void convert_meshes(Converter& c);              // bake, refine, port (meshes.cpp)
void convert_skins(Converter& c);               // inverse bind matrices (skins.cpp)
void convert_animations(Converter& c);          // channels (animations.cpp)
void convert_cameras_and_lights(Converter& c);  // extras.cpp
void write_node_extensions(Converter& c);       // extras.cpp
void write_root_extension(Converter& c);        // extras.cpp
void remove_unused_accessors(Converter& c);     // convert.cpp

}  // namespace curvify::convert_detail
