// Builds small Euclidean glTF scenes in memory: meshes, materials, procedural textures,
// nodes, cameras and point lights. Used by the sample generator and by tests.
#pragma once

#include <array>
#include <string>

#include "curvify/scene.h"

namespace curvify::samples {

using Vec3d = std::array<double, 3>;
using Rgba = std::array<double, 4>;

class SceneBuilder {
 public:
  explicit SceneBuilder(const std::string& scene_name);

  // A checkerboard texture of `cells` x `cells` squares in colours a and b (sRGB 0..255),
  // `size` x `size` pixels.
  int checker_texture(const std::string& name, int cells, std::array<int, 3> a,
                      std::array<int, 3> b, int size = 64);
  // A metallic-roughness material; texture -1 for none. Emissive components above 1 are
  // written as a factor in [0, 1] times KHR_materials_emissive_strength (glTF limits the factor).
  int material(const std::string& name, Rgba base_color, double metallic, double roughness,
               int base_texture = -1, Vec3d emissive = {0, 0, 0});

  // An axis-aligned box centred at the origin with half extents `half` (24 vertices: flat
  // faces; the converter refines them where curvature needs it). UVs repeat per uv_scale units.
  int box_mesh(const std::string& name, Vec3d half, int material, double uv_scale = 1.0);
  // A UV sphere.
  int sphere_mesh(const std::string& name, double radius, int rings, int segments, int material);

  // A node; parent -1 puts it at the scene root. Rotation is a unit quaternion (x,y,z,w).
  int node(const std::string& name, int mesh, Vec3d translation,
           std::array<double, 4> rotation = {0, 0, 0, 1}, Vec3d scale = {1, 1, 1}, int parent = -1);
  // A perspective camera node at `eye` looking at `target` (y up). zfar is finite: the glTF
  // writer always writes it, and the validator rejects zfar 0.
  int camera(const std::string& name, Vec3d eye, Vec3d target, double yfov_degrees, double zfar);
  // A KHR_lights_punctual point light node.
  int point_light(const std::string& name, Vec3d position, Vec3d color, double intensity);
  // A linear translation animation of `node_index` through `points` over `seconds`.
  void translation_path(const std::string& name, int node_index, const std::vector<Vec3d>& points,
                        double seconds);

  // A mesh of one triangle primitive from its vertex arrays (VEC3 positions and normals, VEC2
  // UVs) and triangle indices.
  int add_mesh(const std::string& name, const std::vector<float>& positions,
               const std::vector<float>& normals, const std::vector<float>& uvs,
               const std::vector<std::uint32_t>& indices, int material);

  Scene& scene() { return scene_; }

 private:
  Scene scene_;
};

// A unit quaternion (x,y,z,w) of `radians` about the unit `axis`.
std::array<double, 4> axis_angle(Vec3d axis, double radians);
// An accessor of float values of glTF `type` (TINYGLTF_TYPE_...); its index.
int add_floats(Scene& scene, int type, const std::vector<float>& values);
// One LINEAR animation channel of `path` on `node` with its own sampler.
void add_channel(Scene& scene, tinygltf::Animation& animation, int node, const std::string& path,
                 const std::vector<float>& times, int type, const std::vector<float>& values);
// JOINTS_0 (unsigned byte) and WEIGHTS_0 (float) of a primitive, four of each a vertex.
void add_skin_attributes(Scene& scene, tinygltf::Primitive& primitive,
                         const std::vector<std::uint8_t>& joints,
                         const std::vector<float>& weights);

// The project's sample worlds (after the paper's demos), by name: "lattice", "lego",
// "museum", "space", and "walker" (the museum with a walking skinned figure and a waving
// morph-target flag). Throws Error for an unknown name.
Scene make_sample(const std::string& name);
extern const std::array<const char*, 5> sample_names;

// Feature scenes (feature_scenes.cpp), by name: "vehicle" (a mesh of three primitives in a
// node hierarchy, a mesh used by two nodes, an animation, a camera, a light), "instanced"
// (EXT_mesh_gpu_instancing), "morphed" (morph targets and a weights animation), "skinned"
// (a skin with two joints). Small scenes for tests and fuzz seeds; throws Error for an
// unknown name.
Scene make_feature_scene(const std::string& name);
extern const std::array<const char*, 4> feature_scene_names;

}  // namespace curvify::samples
