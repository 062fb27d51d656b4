// The walker (a skinned figure with a walk cycle along a loop) and the flag (morph targets
// making a travelling wave). Fixed numbers only, so the samples are the same on every run.
#include "figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <utility>
#include <vector>

namespace curvify::samples {
namespace {

constexpr double kPi = std::numbers::pi;

// The figure's joints in the skin's order, each with its parent (-1: the skeleton's root) and
// its bind position in the figure's frame (feet on y = 0, facing +z, its left side at +x).
enum Joint {
  hips,
  spine,
  head,
  thigh_l,
  shin_l,
  thigh_r,
  shin_r,
  arm_l,
  forearm_l,
  arm_r,
  forearm_r
};
struct JointSpec {
  const char* name;
  int parent;
  Vec3d position;
};
constexpr JointSpec kJoints[] = {{"hips", -1, {0, 0.95, 0}},
                                 {"spine", hips, {0, 1.08, 0}},
                                 {"head", spine, {0, 1.47, 0}},
                                 {"thigh_l", hips, {0.09, 0.92, 0}},
                                 {"shin_l", thigh_l, {0.09, 0.47, 0}},
                                 {"thigh_r", hips, {-0.09, 0.92, 0}},
                                 {"shin_r", thigh_r, {-0.09, 0.47, 0}},
                                 {"upper_arm_l", spine, {0.235, 1.42, 0}},
                                 {"forearm_l", arm_l, {0.235, 1.13, 0}},
                                 {"upper_arm_r", spine, {-0.235, 1.42, 0}},
                                 {"forearm_r", arm_r, {-0.235, 1.13, 0}}};
constexpr int kJointCount = int(std::size(kJoints));

// One body part: an upright box weighted to `joint`, its sides cut into `segments` rings along
// y; near each blend joint's height the weight goes over to that joint (half at the joint,
// none `kBlend` away), so the skin bends there instead of breaking.
struct Part {
  int joint;
  double x, z, y0, y1, half_x, half_z;
  int segments;
  std::vector<std::pair<int, double>> blends;  // joint, the height where it takes half
};
constexpr double kBlend = 0.07;

std::vector<Part> body_parts() {
  std::vector<Part> parts = {{hips, 0, 0, 0.84, 1.08, 0.16, 0.10, 3, {{spine, 1.08}}},
                             {spine, 0, 0, 1.08, 1.46, 0.17, 0.10, 4, {{hips, 1.08}}},
                             {head, 0, 0, 1.47, 1.74, 0.09, 0.10, 1, {}}};
  for (const int side : {1, -1}) {
    const int thigh = side > 0 ? thigh_l : thigh_r, shin = side > 0 ? shin_l : shin_r;
    const int arm = side > 0 ? arm_l : arm_r, forearm = side > 0 ? forearm_l : forearm_r;
    const double leg_x = 0.09 * side, arm_x = 0.235 * side;
    parts.push_back({thigh, leg_x, 0, 0.47, 0.92, 0.065, 0.07, 6, {{hips, 0.92}, {shin, 0.47}}});
    parts.push_back({shin, leg_x, 0, 0.06, 0.47, 0.055, 0.06, 6, {{thigh, 0.47}}});
    parts.push_back({shin, leg_x, 0.05, 0, 0.06, 0.05, 0.12, 1, {}});  // the foot
    parts.push_back({arm, arm_x, 0, 1.13, 1.45, 0.045, 0.045, 6, {{spine, 1.42}, {forearm, 1.13}}});
    parts.push_back({forearm, arm_x, 0, 0.84, 1.13, 0.04, 0.04, 6, {{arm, 1.13}}});
  }
  return parts;
}

// Vertex arrays of one skinned primitive.
struct SkinnedMesh {
  std::vector<float> positions, normals, uvs;
  std::vector<std::uint32_t> indices;
  std::vector<std::uint8_t> joints;
  std::vector<float> weights;

  void vertex(const Part& part, Vec3d p, Vec3d n, double u, double v) {
    for (int c = 0; c < 3; ++c) {
      positions.push_back(float(p[std::size_t(c)]));
      normals.push_back(float(n[std::size_t(c)]));
    }
    uvs.insert(uvs.end(), {float(u), float(v)});
    std::uint8_t j[4] = {std::uint8_t(part.joint), 0, 0, 0};
    double w[4] = {1, 0, 0, 0};
    int slot = 1;
    for (const auto& [joint, height] : part.blends) {
      const double share = 0.5 * std::max(0.0, 1 - std::abs(p[1] - height) / kBlend);
      if (share <= 0) continue;
      j[slot] = std::uint8_t(joint);
      w[slot++] = share;
      w[0] -= share;
    }
    joints.insert(joints.end(), std::begin(j), std::end(j));
    for (const double x : w) weights.push_back(float(x));
  }

  void add_box(const Part& part) {
    // The sides: outward normal n, running along (n_z, -n_x) so the rings wind outward.
    const double sides[4][2] = {{1, 0}, {0, -1}, {-1, 0}, {0, 1}};
    for (const auto& n : sides) {
      const std::uint32_t base = std::uint32_t(positions.size() / 3);
      const double half_along = n[0] != 0 ? part.half_z : part.half_x;
      const double cx = part.x + n[0] * part.half_x, cz = part.z + n[1] * part.half_z;
      for (int k = 0; k <= part.segments; ++k) {
        const double t = double(k) / part.segments, y = part.y0 + t * (part.y1 - part.y0);
        for (const double s : {-1.0, 1.0})
          vertex(part, {cx + s * half_along * n[1], y, cz - s * half_along * n[0]}, {n[0], 0, n[1]},
                 (s + 1) / 2, 1 - t);
      }
      for (std::uint32_t k = 0; k < std::uint32_t(part.segments); ++k) {
        const std::uint32_t a = base + 2 * k;  // a, a + 1 on ring k; a + 2, a + 3 on ring k + 1
        indices.insert(indices.end(), {a, a + 1, a + 3, a, a + 3, a + 2});
      }
    }
    // The caps, wound counter-clockwise seen from outside.
    for (const double up : {1.0, -1.0}) {
      const std::uint32_t base = std::uint32_t(positions.size() / 3);
      const double y = up > 0 ? part.y1 : part.y0;
      const double corners[4][2] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
      for (int c = 0; c < 4; ++c) {
        const auto& k = corners[up > 0 ? c : 3 - c];
        vertex(part, {part.x + k[0] * part.half_x, y, part.z + k[1] * part.half_z}, {0, up, 0},
               (k[0] + 1) / 2, (k[1] + 1) / 2);
      }
      for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + k);
    }
  }
};

// A point of the loop at arc length s from its start (x = -half_length on the -z lane): its
// floor position and its heading (the yaw taking the figure's +z there), unwrapped over laps.
struct LoopPoint {
  double x, z, yaw;
};
LoopPoint loop_point(const WalkLoop& loop, double s) {
  const double lane = 2 * loop.half_length, turn = kPi * loop.radius;
  const double length = 2 * (lane + turn);
  const double lap = std::floor(s / length);
  s -= lap * length;
  LoopPoint p;
  const double r = loop.radius, h = loop.half_length;
  if (s < lane) {
    p = {-h + s, r, kPi / 2};
  } else if (s < lane + turn) {
    const double a = (s - lane) / r;
    p = {h + r * std::sin(a), r * std::cos(a), kPi / 2 + a};
  } else if (s < 2 * lane + turn) {
    p = {h - (s - lane - turn), -r, 3 * kPi / 2};
  } else {
    const double a = (s - 2 * lane - turn) / r;
    p = {-h - r * std::sin(a), -r * std::cos(a), 3 * kPi / 2 + a};
  }
  // Mirrored in z: the walk goes round counter-clockwise seen from above, +x on the -z lane.
  return {p.x, -p.z, kPi - p.yaw - 2 * kPi * lap};
}

void push_quaternion(std::vector<float>& out, const std::array<double, 4>& q) {
  for (const double c : q) out.push_back(float(c));
}

}  // namespace

int add_walker(SceneBuilder& b, const WalkLoop& loop) {
  // The figure's frame G stands at the loop's start, facing the way the walk goes; the joints
  // hang below it. The skinned node is a root with no transform of its own (glTF ignores the
  // transforms above a skinned node), so its vertices are the figure's placed by G, and the
  // inverse bind matrices are (G T(p_j))^-1 = T(-p_j) G^-1 for the bind positions p_j.
  const double lap = 2 * (2 * loop.half_length + kPi * loop.radius);
  const double s0 = loop.start_x + loop.half_length;
  const LoopPoint start = loop_point(loop, s0);
  const double c0 = std::cos(start.yaw), s0_yaw = std::sin(start.yaw);
  auto place = [&](float x, float z, bool point) {  // G's rotation about y, then its translation
    return std::pair<float, float>{float(x * c0 + z * s0_yaw + (point ? start.x : 0)),
                                   float(-x * s0_yaw + z * c0 + (point ? start.z : 0))};
  };
  const int material = b.material("walker", {0.75, 0.35, 0.2, 1}, 0.0, 0.6);
  SkinnedMesh body;
  for (const Part& part : body_parts()) body.add_box(part);
  for (std::size_t i = 0; i < body.positions.size(); i += 3) {
    std::tie(body.positions[i], body.positions[i + 2]) =
        place(body.positions[i], body.positions[i + 2], true);
    std::tie(body.normals[i], body.normals[i + 2]) =
        place(body.normals[i], body.normals[i + 2], false);
  }
  const int mesh =
      b.add_mesh("walker", body.positions, body.normals, body.uvs, body.indices, material);
  Scene& scene = b.scene();
  add_skin_attributes(scene, scene.document.meshes[std::size_t(mesh)].primitives[0], body.joints,
                      body.weights);

  const int frame = b.node("walker", -1, {start.x, 0, start.z}, axis_angle({0, 1, 0}, start.yaw));
  std::vector<int> nodes;
  std::vector<float> inverse_bind;
  const double back_x = -(c0 * start.x - s0_yaw * start.z),
               back_z = -(s0_yaw * start.x + c0 * start.z);
  for (const JointSpec& j : kJoints) {
    Vec3d local = j.position;
    if (j.parent >= 0)
      for (int c = 0; c < 3; ++c)
        local[std::size_t(c)] -= kJoints[std::size_t(j.parent)].position[std::size_t(c)];
    nodes.push_back(b.node(j.name, -1, local, {0, 0, 0, 1}, {1, 1, 1},
                           j.parent >= 0 ? nodes[std::size_t(j.parent)] : frame));
    // Column-major: the columns of R_y(yaw)^T, then -R^T start - p_j.
    const float m[16] = {float(c0),
                         0,
                         float(s0_yaw),
                         0,
                         0,
                         1,
                         0,
                         0,
                         float(-s0_yaw),
                         0,
                         float(c0),
                         0,
                         float(back_x - j.position[0]),
                         float(-j.position[1]),
                         float(back_z - j.position[2]),
                         1};
    inverse_bind.insert(inverse_bind.end(), std::begin(m), std::end(m));
  }
  const int body_node = b.node("walker_body", mesh, {0, 0, 0});
  tinygltf::Skin skin;
  skin.name = "walker_skin";
  skin.skeleton = nodes[hips];
  skin.joints = nodes;
  skin.inverseBindMatrices = add_floats(scene, TINYGLTF_TYPE_MAT4, inverse_bind);
  scene.document.skins.push_back(skin);
  scene.document.nodes[std::size_t(body_node)].skin = int(scene.document.skins.size()) - 1;

  // The walk cycle, phase u = 2 pi t / stride: the left leg swings forward while cos u > 0
  // (its knee bending most at mid-swing), the arms swing against the legs, the hips bob twice
  // a stride and twist against the spine. The hips follow the loop in P's frame.
  const int keys_per_stride = 8, keys = loop.strides * keys_per_stride + 1;
  const double speed = lap / loop.seconds();
  std::vector<float> times, hip_path;
  std::vector<std::vector<float>> rotations(kJointCount);
  for (int k = 0; k < keys; ++k) {
    const double t = loop.seconds() * k / (keys - 1);
    const double u = 2 * kPi * k / keys_per_stride, su = std::sin(u), cu = std::cos(u);
    times.push_back(float(t));
    const LoopPoint p = loop_point(loop, s0 + speed * t);
    const double dx = p.x - start.x, dz = p.z - start.z;  // into P's frame: rotate by -yaw
    hip_path.insert(hip_path.end(), {float(dx * c0 - dz * s0_yaw),
                                     float(kJoints[hips].position[1] + 0.02 * std::cos(2 * u)),
                                     float(dx * s0_yaw + dz * c0)});
    const Vec3d y = {0, 1, 0}, x = {1, 0, 0};
    push_quaternion(rotations[hips], axis_angle(y, p.yaw - start.yaw - 0.08 * su));
    push_quaternion(rotations[spine], axis_angle(y, 0.12 * su));
    for (const int side : {1, -1}) {
      const double swing = 0.38 * side * su;  // forward is positive
      const double lift = std::max(0.0, side * cu);
      push_quaternion(rotations[side > 0 ? thigh_l : thigh_r], axis_angle(x, -swing));
      push_quaternion(rotations[side > 0 ? shin_l : shin_r],
                      axis_angle(x, 0.1 + 0.95 * lift * lift));
      const double arm = -0.3 * side * su;
      push_quaternion(rotations[side > 0 ? arm_l : arm_r], axis_angle(x, -arm));
      push_quaternion(rotations[side > 0 ? forearm_l : forearm_r],
                      axis_angle(x, -(0.25 + 0.25 * std::max(0.0, arm) / 0.3)));
    }
  }
  tinygltf::Animation walk;
  walk.name = "walk";
  add_channel(scene, walk, nodes[hips], "translation", times, TINYGLTF_TYPE_VEC3, hip_path);
  for (int j = 0; j < kJointCount; ++j)
    if (!rotations[std::size_t(j)].empty())
      add_channel(scene, walk, nodes[std::size_t(j)], "rotation", times, TINYGLTF_TYPE_VEC4,
                  rotations[std::size_t(j)]);
  scene.document.animations.push_back(walk);
  return nodes[hips];
}

int add_flag(SceneBuilder& b, Vec3d pole_base, double period_seconds, int periods) {
  const double pole_height = 2.9, width = 1.2, height = 0.8;
  const int nx = 24, ny = 16;
  const int pole_material = b.material("flag_pole", {0.35, 0.3, 0.25, 1}, 0.2, 0.5);
  const int pole = b.box_mesh("flag_pole", {0.025, pole_height / 2, 0.025}, pole_material);
  b.node("flag_pole", pole, {pole_base[0], pole_base[1] + pole_height / 2, pole_base[2]});
  const int cloth = b.checker_texture("flag_cloth", 4, {200, 30, 40}, {240, 235, 220}, 32);
  const int material = b.material("flag", {1, 1, 1, 1}, 0.0, 0.8, cloth);
  b.scene().document.materials[std::size_t(material)].doubleSided = true;

  std::vector<float> p, n, uv;
  std::vector<std::uint32_t> idx;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      p.insert(p.end(), {float(width * i / nx), float(height * j / ny), 0.0f});
      n.insert(n.end(), {0.0f, 0.0f, 1.0f});
      uv.insert(uv.end(), {float(double(i) / nx), float(1 - double(j) / ny)});
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a = std::uint32_t(j * (nx + 1) + i), c = a + std::uint32_t(nx + 1);
      idx.insert(idx.end(), {a, a + 1, c + 1, a, c + 1, c});
    }
  const int mesh = b.add_mesh("flag", p, n, uv, idx, material);
  Scene& scene = b.scene();

  // Target k displaces z by (4/3) a(x) sin(theta + 2 pi k / 3), theta = kappa x + (pi / 2) y / h
  // and a growing from 0 at the pole; with the weights (1 + cos(omega t + 2 pi k / 3)) / 2 the
  // three add up to a(x) sin(theta - omega t), a wave running away from the pole. Normal deltas:
  // each target's surface normal at weight 1 less the flat one.
  const double kappa = 2 * kPi * 1.5 / width, tilt = kPi / 2 / height, amplitude = 0.12;
  for (int k = 0; k < 3; ++k) {
    std::vector<float> dp, dn;
    const double phase = 2 * kPi * k / 3;
    for (std::size_t v = 0; v < p.size() / 3; ++v) {
      const double x = p[v * 3], y = p[v * 3 + 1];
      const double a = 4.0 / 3.0 * amplitude * x / width, da = 4.0 / 3.0 * amplitude / width;
      const double theta = kappa * x + tilt * y + phase;
      const double fx = da * std::sin(theta) + a * kappa * std::cos(theta);
      const double fy = a * tilt * std::cos(theta);
      const double norm = std::sqrt(fx * fx + fy * fy + 1);
      dp.insert(dp.end(), {0.0f, 0.0f, float(a * std::sin(theta))});
      dn.insert(dn.end(), {float(-fx / norm), float(-fy / norm), float(1 / norm - 1)});
    }
    std::map<std::string, int> target;
    target["POSITION"] = add_floats(scene, TINYGLTF_TYPE_VEC3, dp);
    target["NORMAL"] = add_floats(scene, TINYGLTF_TYPE_VEC3, dn);
    scene.document.meshes[std::size_t(mesh)].primitives[0].targets.push_back(target);
  }
  scene.document.meshes[std::size_t(mesh)].weights = {0, 0, 0};
  const int node =
      b.node("flag", mesh,
             {pole_base[0] + 0.025, pole_base[1] + pole_height - 0.05 - height, pole_base[2]});
  const int keys_per_period = 12, keys = periods * keys_per_period + 1;
  std::vector<float> times, weights;
  for (int i = 0; i < keys; ++i) {
    times.push_back(float(period_seconds * i / keys_per_period));
    for (int k = 0; k < 3; ++k)
      weights.push_back(
          float(0.5 * (1 + std::cos(2 * kPi * i / keys_per_period + 2 * kPi * k / 3))));
  }
  tinygltf::Animation wave;
  wave.name = "wave";
  add_channel(scene, wave, node, "weights", times, TINYGLTF_TYPE_SCALAR, weights);
  scene.document.animations.push_back(wave);
  return node;
}

}  // namespace curvify::samples
