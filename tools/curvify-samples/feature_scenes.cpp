// Feature scenes: small Euclidean scenes that each carry one structure real assets bring and
// the converter must keep (docs/samples.md). The test suite converts them in every geometry
// (tests/inspect/conformance.sh) and the fuzzers start from them (fuzz/make_seeds.cpp), so
// they stay small: a few hundred vertices, a few KiB as .glb.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "scene_builder.h"

namespace curvify::samples {

const std::array<const char*, 4> feature_scene_names = {"vehicle", "instanced", "morphed",
                                                        "skinned"};

namespace {

// Moves the primitives of the last mesh into mesh `target` and drops the last mesh: the
// builder makes one primitive a mesh, a multi-primitive mesh is assembled from them.
void merge_last_mesh_into(Scene& scene, int target) {
  auto& meshes = scene.document.meshes;
  for (auto& p : meshes.back().primitives) meshes[std::size_t(target)].primitives.push_back(p);
  meshes.pop_back();
}

void add_extension_used(Scene& scene, const char* name) {
  auto& used = scene.document.extensionsUsed;
  if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
}

// The shape of a vehicle model that once broke the converter: one mesh of three
// triangle primitives with their own materials (one textured), on a child of a root node that
// turns Y-up into Z-up; a second mesh, the wheel, used by two grandchild nodes with a rotation;
// an animation on the wheel nodes; a camera and a point light.
Scene make_vehicle() {
  SceneBuilder b("vehicle");
  const int paint = b.checker_texture("vehicle_paint", 4, {200, 40, 30}, {240, 200, 60}, 8);
  const int body_material = b.material("body", {1, 1, 1, 1}, 0.3, 0.5, paint);
  const int glass = b.material("glass", {0.5, 0.7, 0.9, 1}, 0.0, 0.1);
  const int trim = b.material("trim", {0.2, 0.2, 0.2, 1}, 0.8, 0.3);
  const int rubber = b.material("rubber", {0.05, 0.05, 0.05, 1}, 0.0, 0.9);

  const int body = b.box_mesh("vehicle_body", {1.2, 0.3, 0.5}, body_material, 0.5);
  b.sphere_mesh("vehicle_cabin", 0.45, 4, 8, glass);
  merge_last_mesh_into(b.scene(), body);
  b.box_mesh("vehicle_bumper", {0.1, 0.1, 0.55}, trim);
  merge_last_mesh_into(b.scene(), body);
  // The cabin sits on the body, the bumper in front: move their vertices there.
  auto& prims = b.scene().document.meshes[std::size_t(body)].primitives;
  const std::pair<std::size_t, Vec3d> offsets[] = {{1, {0.1, 0.35, 0}}, {2, {1.25, -0.1, 0}}};
  for (const auto& [index, offset] : offsets) {
    AccessorData& p = b.scene().accessor(prims[index].attributes.at("POSITION"));
    for (std::size_t i = 0; i < p.count; ++i)
      for (int c = 0; c < 3; ++c) p.set(i, c, p.get(i, c) + offset[std::size_t(c)]);
  }
  const int wheel = b.sphere_mesh("vehicle_wheel", 0.3, 4, 8, rubber);

  const int root = b.node("z_up", -1, {0, 0, 0}, axis_angle({1, 0, 0}, -std::numbers::pi / 2));
  const int chassis = b.node("chassis", body, {0, 0, 0.6},
                             axis_angle({1, 0, 0}, std::numbers::pi / 2), {1, 1, 1}, root);
  const Vec3d axle = {0, 0, 1};
  const int front =
      b.node("wheel_front", wheel, {0.8, -0.35, 0.55}, axis_angle(axle, 0.3), {1, 1, 0.5}, chassis);
  const int back = b.node("wheel_back", wheel, {-0.8, -0.35, 0.55}, axis_angle(axle, -0.3),
                          {1, 1, 0.5}, chassis);
  b.camera("chase", {-4, 2.5, 3}, {0, 0.3, 0}, 50, 100);
  b.point_light("headlight", {2, 1.5, 1}, {1, 0.95, 0.8}, 20);

  tinygltf::Animation roll;
  roll.name = "roll";
  for (const int node : {front, back}) {
    std::vector<float> rotations;
    for (int k = 0; k < 3; ++k) {
      const auto q = axis_angle(axle, k * std::numbers::pi);
      rotations.insert(rotations.end(), {float(q[0]), float(q[1]), float(q[2]), float(q[3])});
    }
    add_channel(b.scene(), roll, node, "rotation", {0, 0.5, 1}, TINYGLTF_TYPE_VEC4, rotations);
  }
  b.scene().document.animations.push_back(roll);
  return std::move(b.scene());
}

// EXT_mesh_gpu_instancing: one box drawn at 3 x 3 places, each with its own rotation and scale.
Scene make_instanced() {
  SceneBuilder b("instanced");
  const int material = b.material("crate", {0.7, 0.5, 0.3, 1}, 0.0, 0.8);
  const int box = b.box_mesh("crate", {0.3, 0.3, 0.3}, material);
  const int node = b.node("crates", box, {0, 0.3, 0});
  std::vector<float> translations, rotations, scales;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      translations.insert(translations.end(), {float(1.2 * (i - 1)), 0.0f, float(1.2 * (j - 1))});
      const auto q = axis_angle({0, 1, 0}, 0.35 * (3 * i + j));
      rotations.insert(rotations.end(), {float(q[0]), float(q[1]), float(q[2]), float(q[3])});
      const float s = float(0.6 + 0.1 * (i + j));
      scales.insert(scales.end(), {s, s, s});
    }
  tinygltf::Value::Object attributes;
  attributes["TRANSLATION"] =
      tinygltf::Value(add_floats(b.scene(), TINYGLTF_TYPE_VEC3, translations));
  attributes["ROTATION"] = tinygltf::Value(add_floats(b.scene(), TINYGLTF_TYPE_VEC4, rotations));
  attributes["SCALE"] = tinygltf::Value(add_floats(b.scene(), TINYGLTF_TYPE_VEC3, scales));
  tinygltf::Value::Object instancing;
  instancing["attributes"] = tinygltf::Value(attributes);
  b.scene().document.nodes[std::size_t(node)].extensions["EXT_mesh_gpu_instancing"] =
      tinygltf::Value(instancing);
  add_extension_used(b.scene(), "EXT_mesh_gpu_instancing");
  b.camera("overview", {3, 3, 4}, {0, 0, 0}, 50, 100);
  return std::move(b.scene());
}

// Morph targets: a sphere with two targets (a bulge along x, a squash along y, each with
// position and normal displacements), default weights, and an animation of the weights.
Scene make_morphed() {
  SceneBuilder b("morphed");
  const int material = b.material("blob", {0.3, 0.8, 0.4, 1}, 0.0, 0.5);
  const int mesh = b.sphere_mesh("blob", 0.5, 6, 10, material);
  Scene& scene = b.scene();
  tinygltf::Primitive& prim = scene.document.meshes[std::size_t(mesh)].primitives[0];
  const AccessorData position = scene.accessor(prim.attributes.at("POSITION"));  // a copy:
  const std::size_t count = position.count;  // add_accessor below may move the data
  for (int target = 0; target < 2; ++target) {
    std::vector<float> dp, dn;
    for (std::size_t i = 0; i < count; ++i) {
      const double x = position.get(i, 0), y = position.get(i, 1);
      const Vec3d d = target == 0 ? Vec3d{0.4 * x * x, 0, 0} : Vec3d{0, -0.5 * y, 0};
      dp.insert(dp.end(), {float(d[0]), float(d[1]), float(d[2])});
      dn.insert(dn.end(), {0.0f, float(target == 1 ? 0.1 * y : 0.0), 0.0f});
    }
    std::map<std::string, int> attributes;
    attributes["POSITION"] = add_floats(scene, TINYGLTF_TYPE_VEC3, dp);
    attributes["NORMAL"] = add_floats(scene, TINYGLTF_TYPE_VEC3, dn);
    scene.document.meshes[std::size_t(mesh)].primitives[0].targets.push_back(attributes);
  }
  scene.document.meshes[std::size_t(mesh)].weights = {0.5, 0.0};
  const int node = b.node("blob", mesh, {0, 0.5, 0});
  tinygltf::Animation breathe;
  breathe.name = "breathe";
  add_channel(scene, breathe, node, "weights", {0, 1, 2}, TINYGLTF_TYPE_SCALAR,
              {0, 0, 1, 0.5, 0, 1});
  scene.document.animations.push_back(breathe);
  b.camera("front", {0, 1, 3}, {0, 0.5, 0}, 45, 100);
  return std::move(b.scene());
}

// A skin: a column of three boxes (one primitive) bound to a chain of two joints, the upper
// joint bending in an animation.
Scene make_skinned() {
  SceneBuilder b("skinned");
  const int material = b.material("column", {0.8, 0.8, 0.9, 1}, 0.0, 0.6);
  const int mesh = b.box_mesh("column", {0.2, 0.2, 0.2}, material);
  for (int k = 1; k < 3; ++k) {
    b.box_mesh("column", {0.2, 0.2, 0.2}, material);
    Scene& s = b.scene();
    AccessorData& p = s.accessor(s.document.meshes.back().primitives[0].attributes.at("POSITION"));
    for (std::size_t i = 0; i < p.count; ++i) p.set(i, 1, p.get(i, 1) + 0.4 * k);
    merge_last_mesh_into(s, mesh);
  }
  Scene& scene = b.scene();
  // The mesh as it stands in the scene (y from 0 to 1.2): the skinned node is a root without a
  // transform, as the validator asks of skinned nodes (glTF skins ignore the node's placement),
  // so the unskinned fallback is drawn where the skin puts it. Joints and weights: box k
  // belongs to joint 0 below y = 0.6 and to joint 1 above, blended in the middle box; a joint
  // index is 0 where its weight is 0 (the validator warns of others).
  auto& prims = scene.document.meshes[std::size_t(mesh)].primitives;
  for (auto& prim : prims) {
    AccessorData& p = scene.accessor(prim.attributes.at("POSITION"));
    for (std::size_t i = 0; i < p.count; ++i) p.set(i, 1, p.get(i, 1) + 0.2);
    std::vector<std::uint8_t> joints(p.count * 4, 0);
    std::vector<float> weights;
    for (std::size_t i = 0; i < p.count; ++i) {
      const double t = std::clamp((p.get(i, 1) - 0.4) / 0.4, 0.0, 1.0);
      joints[i * 4 + 1] = t > 0 ? 1 : 0;
      weights.insert(weights.end(), {float(1 - t), float(t), 0.0f, 0.0f});
    }
    add_skin_attributes(scene, prim, joints, weights);
  }
  const int root = b.node("column", -1, {0, 0.2, 0});
  const int base = b.node("joint_base", -1, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}, root);
  const int upper = b.node("joint_upper", -1, {0, 0.4, 0}, {0, 0, 0, 1}, {1, 1, 1}, base);
  const int skinned = b.node("column_mesh", mesh, {0, 0, 0});
  tinygltf::Skin skin;
  skin.name = "column_skin";
  skin.skeleton = base;
  skin.joints = {base, upper};
  // Inverse bind matrices (column-major): the joints sit at y = 0.2 and y = 0.6 in the mesh.
  std::vector<float> inverse_bind;
  for (const double y : {0.2, 0.6}) {
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, float(-y), 0, 1};
    inverse_bind.insert(inverse_bind.end(), std::begin(m), std::end(m));
  }
  skin.inverseBindMatrices = add_floats(scene, TINYGLTF_TYPE_MAT4, inverse_bind);
  scene.document.skins.push_back(skin);
  scene.document.nodes[std::size_t(skinned)].skin = 0;
  tinygltf::Animation bend;
  bend.name = "bend";
  std::vector<float> rotations;
  for (const double a : {0.0, 0.6, 0.0}) {
    const auto q = axis_angle({0, 0, 1}, a);
    rotations.insert(rotations.end(), {float(q[0]), float(q[1]), float(q[2]), float(q[3])});
  }
  add_channel(scene, bend, upper, "rotation", {0, 1, 2}, TINYGLTF_TYPE_VEC4, rotations);
  scene.document.animations.push_back(bend);
  b.camera("side", {0, 0.8, 3}, {0, 0.6, 0}, 45, 100);
  return std::move(b.scene());
}

}  // namespace

Scene make_feature_scene(const std::string& name) {
  if (name == "vehicle") return make_vehicle();
  if (name == "instanced") return make_instanced();
  if (name == "morphed") return make_morphed();
  if (name == "skinned") return make_skinned();
  throw Error("curvify-samples: unknown feature scene '" + name +
              "' (vehicle, instanced, morphed, skinned)");
}

}  // namespace curvify::samples
