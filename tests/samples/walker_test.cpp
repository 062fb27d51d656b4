// The walker sample (samples/walker.glb, docs/samples.md): the figure's skeleton is the one
// promised, its skin blends at the joints and is bound where it stands, its walk loops and
// keeps the figure on the floor, inside the museum and through the doorways; the flag's three
// targets make a wave that loops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "curvify/fallback_pose.h"
#include "curvify/io.h"
#include "test_paths.h"

namespace curvify::test {
namespace {

namespace fs = std::filesystem;

const Scene& walker() {
  static const Scene scene = read_scene(fs::path(CURVIFY_SOURCE_DIR) / "samples" / "walker.glb");
  return scene;
}

int node_named(const tinygltf::Model& d, const std::string& name) {
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    if (d.nodes[i].name == name) return int(i);
  ADD_FAILURE() << "no node " << name;
  return -1;
}

int animation_named(const tinygltf::Model& d, const std::string& name) {
  for (std::size_t i = 0; i < d.animations.size(); ++i)
    if (d.animations[i].name == name) return int(i);
  ADD_FAILURE() << "no animation " << name;
  return -1;
}

// The skinned node of the figure.
int body_node(const tinygltf::Model& d) {
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    if (d.nodes[i].skin >= 0) return int(i);
  ADD_FAILURE() << "no skinned node";
  return -1;
}

TEST(WalkerSample, TheSkeletonIsHipsSpineHeadLegsAndArms) {
  const tinygltf::Model& d = walker().document;
  ASSERT_EQ(d.skins.size(), 1u);
  const tinygltf::Skin& skin = d.skins[0];
  EXPECT_EQ(skin.joints.size(), 11u);
  std::map<int, int> parent;
  for (std::size_t n = 0; n < d.nodes.size(); ++n)
    for (const int c : d.nodes[n].children) parent[c] = int(n);
  const std::pair<const char*, const char*> edges[] = {
      {"spine", "hips"},        {"head", "spine"},
      {"thigh_l", "hips"},      {"shin_l", "thigh_l"},
      {"thigh_r", "hips"},      {"shin_r", "thigh_r"},
      {"upper_arm_l", "spine"}, {"forearm_l", "upper_arm_l"},
      {"upper_arm_r", "spine"}, {"forearm_r", "upper_arm_r"}};
  for (const auto& [child, above] : edges) {
    SCOPED_TRACE(child);
    const int c = node_named(d, child);
    ASSERT_GE(c, 0);
    EXPECT_EQ(parent[c], node_named(d, above));
    EXPECT_NE(std::find(skin.joints.begin(), skin.joints.end(), c), skin.joints.end());
  }
  EXPECT_EQ(skin.skeleton, node_named(d, "hips"));
}

// Every vertex's weights sum to 1; most parts are rigid (weight 1 to one joint), and each
// joint of the figure shares vertices with its neighbours where the skin bends.
TEST(WalkerSample, TheSkinBlendsAtTheJoints) {
  const Scene& s = walker();
  const tinygltf::Model& d = s.document;
  const int body = body_node(d);
  ASSERT_GE(body, 0);
  const tinygltf::Skin& skin = d.skins[std::size_t(d.nodes[std::size_t(body)].skin)];
  std::map<int, std::string> joint_name;
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    joint_name[int(j)] = d.nodes[std::size_t(skin.joints[j])].name;
  std::set<std::pair<std::string, std::string>> blended;
  std::size_t rigid = 0, vertices = 0;
  for (const auto& p : d.meshes[std::size_t(d.nodes[std::size_t(body)].mesh)].primitives)
    for (std::size_t i = 0; i < s.accessor(p.attributes.at("POSITION")).count; ++i, ++vertices) {
      const Influences inf = vertex_influences(s, p, i);
      double sum = 0;
      std::vector<std::string> used;
      for (std::size_t k = 0; k < inf.weights.size(); ++k) {
        sum += inf.weights[k];
        if (inf.weights[k] > 0) used.push_back(joint_name[inf.joints[k]]);
      }
      EXPECT_NEAR(sum, 1.0, 1e-6);
      if (used.size() == 1) ++rigid;
      for (std::size_t a = 0; a < used.size(); ++a)
        for (std::size_t b = 0; b < used.size(); ++b)
          if (a != b) blended.insert({used[a], used[b]});
    }
  EXPECT_GT(rigid, vertices / 3);
  EXPECT_LT(rigid, vertices);
  for (const auto& pair :
       std::vector<std::pair<std::string, std::string>>{{"hips", "spine"},
                                                        {"hips", "thigh_l"},
                                                        {"thigh_l", "shin_l"},
                                                        {"hips", "thigh_r"},
                                                        {"thigh_r", "shin_r"},
                                                        {"spine", "upper_arm_l"},
                                                        {"upper_arm_l", "forearm_l"},
                                                        {"spine", "upper_arm_r"},
                                                        {"upper_arm_r", "forearm_r"}})
    EXPECT_TRUE(blended.count(pair)) << pair.first << " and " << pair.second;
}

// At rest every joint matrix world * inverseBindMatrix is the skinned node's world matrix: the
// figure stands where its mesh is (the bind pose is the rest pose).
TEST(WalkerSample, TheRestPoseIsTheBindPose) {
  const Scene& s = walker();
  const int body = body_node(s.document);
  ASSERT_GE(body, 0);
  const std::vector<Mat4> world = posed_fallback_world_matrices(s, PoseSample{});
  const auto joints = fallback_joint_matrices(
      s, s.document.skins[std::size_t(s.document.nodes[std::size_t(body)].skin)], world);
  ASSERT_EQ(joints.size(), 11u);
  for (const Mat4& j : joints)
    for (int e = 0; e < 16; ++e)
      EXPECT_NEAR(j.m[std::size_t(e)], world[std::size_t(body)].m[std::size_t(e)], 1e-6);
}

// The skinned figure at every key of the walk (glTF skinning of the fallback): on the floor,
// inside the museum's walls, through the partitions at x = +-4 only in their doorways
// (|z| < 0.8); its hips go along the hall (more than 8 m in x); the walk is LINEAR, several keys
// a second, and its last key is its first (it loops).
TEST(WalkerSample, TheWalkStaysOnTheFloorAndGoesThroughTheDoorways) {
  const Scene& s = walker();
  const tinygltf::Model& d = s.document;
  const int walk = animation_named(d, "walk"), body = body_node(d);
  ASSERT_GE(walk, 0);
  ASSERT_GE(body, 0);
  const tinygltf::Animation& a = d.animations[std::size_t(walk)];
  EXPECT_GE(a.channels.size(), 10u);
  const AccessorData& times = s.accessor(a.samplers.at(0).input);
  const double seconds = times.get(times.count - 1, 0);
  EXPECT_GE(double(times.count) / seconds, 4.0) << "keys a second";
  for (const auto& sampler : a.samplers) {
    EXPECT_EQ(sampler.interpolation, "LINEAR");
    const AccessorData& out = s.accessor(sampler.output);
    // The last key is the first (a rotation may come back as -q, the same rotation).
    auto distance = [&](double sign) {
      double worst = 0;
      for (int c = 0; c < int(out.components()); ++c)
        worst = std::max(worst, std::abs(out.get(0, c) - sign * out.get(out.count - 1, c)));
      return worst;
    };
    const double first_last =
        out.components() == 4 ? std::min(distance(1), distance(-1)) : distance(1);
    EXPECT_LT(first_last, 1e-5) << "the walk loops";
  }
  const tinygltf::Skin& skin = d.skins[std::size_t(d.nodes[std::size_t(body)].skin)];
  const tinygltf::Primitive& p =
      d.meshes[std::size_t(d.nodes[std::size_t(body)].mesh)].primitives.at(0);
  const AccessorData& position = s.accessor(p.attributes.at("POSITION"));
  double min_hips_x = 1e9, max_hips_x = -1e9;
  for (std::size_t k = 0; k < times.count; ++k) {
    const PoseSample pose{walk, times.get(k, 0)};
    const std::vector<Mat4> world = posed_fallback_world_matrices(s, pose);
    const double hips_x = world[std::size_t(node_named(d, "hips"))](0, 3);
    min_hips_x = std::min(min_hips_x, hips_x), max_hips_x = std::max(max_hips_x, hips_x);
    const std::vector<Mat4> joints = fallback_joint_matrices(s, skin, world);
    double lowest = 1e9;
    for (std::size_t i = 0; i < position.count; ++i) {
      const Vec3 x = skin_point(joints, vertex_influences(s, p, i),
                                {position.get(i, 0), position.get(i, 1), position.get(i, 2)});
      lowest = std::min(lowest, x.y);
      ASSERT_LT(std::abs(x.x), 11.9) << pose_name(s, pose);
      ASSERT_LT(std::abs(x.z), 3.9) << pose_name(s, pose);
      for (const double wall : {-4.0, 4.0}) {
        if (std::abs(x.x - wall) < 0.1) {
          ASSERT_LT(std::abs(x.z), 0.8) << pose_name(s, pose);
        }
      }
    }
    EXPECT_GT(lowest, -0.05) << pose_name(s, pose);
    EXPECT_LT(lowest, 0.1) << pose_name(s, pose);
  }
  EXPECT_GT(max_hips_x - min_hips_x, 8.0);
}

// The flag: a grid of at least 24 x 16 quads with three targets (position and normal deltas)
// and a weights animation that loops and moves the cloth by several centimetres.
TEST(WalkerSample, TheFlagWavesByThreeMorphTargets) {
  const Scene& s = walker();
  const tinygltf::Model& d = s.document;
  const int flag = node_named(d, "flag"), wave = animation_named(d, "wave");
  ASSERT_GE(flag, 0);
  ASSERT_GE(wave, 0);
  const tinygltf::Mesh& mesh = d.meshes[std::size_t(d.nodes[std::size_t(flag)].mesh)];
  const tinygltf::Primitive& p = mesh.primitives.at(0);
  EXPECT_GE(s.accessor(p.attributes.at("POSITION")).count, 25u * 17u);
  ASSERT_EQ(p.targets.size(), 3u);
  for (const auto& t : p.targets) EXPECT_TRUE(t.count("POSITION") && t.count("NORMAL"));
  const tinygltf::Animation& a = d.animations[std::size_t(wave)];
  ASSERT_EQ(a.channels.size(), 1u);
  EXPECT_EQ(a.channels[0].target_path, "weights");
  EXPECT_EQ(a.channels[0].target_node, flag);
  const AccessorData& w = s.accessor(a.samplers.at(0).output);
  const AccessorData& times = s.accessor(a.samplers.at(0).input);
  ASSERT_EQ(w.count, 3 * times.count);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(w.get(k, 0), w.get(w.count - 3 + k, 0), 1e-6);
  // The largest z displacement of the weighted sum at the keys.
  double largest = 0;
  const AccessorData& d0 = s.accessor(p.targets[0].at("POSITION"));
  for (std::size_t key = 0; key < times.count; ++key)
    for (std::size_t i = 0; i < d0.count; ++i) {
      double z = 0;
      for (std::size_t k = 0; k < 3; ++k)
        z += w.get(3 * key + k, 0) * s.accessor(p.targets[k].at("POSITION")).get(i, 2);
      largest = std::max(largest, std::abs(z));
    }
  EXPECT_GT(largest, 0.05);
  EXPECT_LT(largest, 0.3);
}

}  // namespace
}  // namespace curvify::test
