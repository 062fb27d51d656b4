// The feature scenes of curvify-samples --features (tools/curvify-samples/feature_scenes.cpp):
// the tool writes them, each carries the structure its name promises, reads back unchanged,
// stays small (they seed the fuzzers), and the same call gives the same bytes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include "curvify/io.h"
#include "test_paths.h"

namespace curvify::test {
namespace {

namespace fs = std::filesystem;

const char* const kScenes[] = {"vehicle", "instanced", "morphed", "skinned"};

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class FeatureScenes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("curvify-feature-scenes-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    for (const char* run : {"a", "b"}) {
      const std::string command = "'" + std::string(CURVIFY_SAMPLES_TOOL) + "' '" +
                                  (dir_ / run).string() + "' --features > '" +
                                  (dir_.string() + ".log") + "' 2>&1";
      const int status = std::system(command.c_str());
      exit_code_ = std::max(exit_code_, WIFEXITED(status) ? WEXITSTATUS(status) : 99);
    }
    const std::string gltf = "'" + std::string(CURVIFY_SAMPLES_TOOL) + "' '" +
                             (dir_ / "gltf").string() + "' vehicle --gltf >> '" +
                             (dir_.string() + ".log") + "' 2>&1";
    const int status = std::system(gltf.c_str());
    exit_code_ = std::max(exit_code_, WIFEXITED(status) ? WEXITSTATUS(status) : 99);
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    fs::remove(dir_.string() + ".log");
  }
  static Scene scene(const std::string& name) { return read_scene(dir_ / "a" / (name + ".glb")); }
  static fs::path dir_;
  static int exit_code_;
};
fs::path FeatureScenes::dir_;
int FeatureScenes::exit_code_ = 0;

TEST_F(FeatureScenes, AreWrittenSmallAndDeterministic) {
  ASSERT_EQ(exit_code_, 0) << bytes(dir_.string() + ".log");
  for (const char* name : kScenes) {
    SCOPED_TRACE(name);
    const fs::path a = dir_ / "a" / (std::string(name) + ".glb");
    ASSERT_TRUE(fs::exists(a));
    EXPECT_LT(fs::file_size(a), 12u << 10) << "small enough to seed the convert fuzzer (16 KiB)";
    EXPECT_TRUE(bytes(a) == bytes(dir_ / "b" / (std::string(name) + ".glb")));
  }
  // No sample among them: --features writes only the feature scenes.
  EXPECT_FALSE(fs::exists(dir_ / "a" / "lattice.glb"));
  // .gltf: a .bin and the images beside it, named after the output.
  EXPECT_TRUE(fs::exists(dir_ / "gltf" / "vehicle.bin"));
  EXPECT_TRUE(fs::exists(dir_ / "gltf" / "vehicle_0.png"));
}

// One mesh of three primitives with their own materials on a child of a rotated root, a mesh
// used by two grandchild nodes, an animation on those nodes, a camera and a light.
TEST_F(FeatureScenes, VehicleHasSeveralPrimitivesANodeTreeAndASharedMesh) {
  const tinygltf::Model d = scene("vehicle").document;
  std::size_t most_primitives = 0;
  std::set<int> materials;
  for (const auto& m : d.meshes) {
    most_primitives = std::max(most_primitives, m.primitives.size());
    if (m.primitives.size() == 3)
      for (const auto& p : m.primitives) materials.insert(p.material);
  }
  EXPECT_EQ(most_primitives, 3u);
  EXPECT_EQ(materials.size(), 3u);
  std::map<int, int> users;
  std::map<int, int> parent;
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    if (d.nodes[n].mesh >= 0) ++users[d.nodes[n].mesh];
    for (int c : d.nodes[n].children) parent[c] = int(n);
  }
  int shared_mesh_nodes = 0, deepest = 0;
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    if (d.nodes[n].mesh >= 0 && users[d.nodes[n].mesh] == 2) {
      ++shared_mesh_nodes;
      EXPECT_FALSE(d.nodes[n].rotation.empty());
    }
    int depth = 0;
    for (int at = int(n); parent.count(at); at = parent[at]) ++depth;
    deepest = std::max(deepest, depth);
  }
  EXPECT_EQ(shared_mesh_nodes, 2);
  EXPECT_EQ(deepest, 2) << "grandchildren of the root";
  ASSERT_EQ(d.animations.size(), 1u);
  for (const auto& c : d.animations[0].channels)
    EXPECT_EQ(users[d.nodes[std::size_t(c.target_node)].mesh], 2);
  EXPECT_FALSE(d.cameras.empty());
  EXPECT_FALSE(d.lights.empty());
  EXPECT_FALSE(d.images.empty());
}

TEST_F(FeatureScenes, InstancedUsesGpuInstancing) {
  const tinygltf::Model d = scene("instanced").document;
  int instanced = 0;
  for (const auto& n : d.nodes)
    if (const auto it = n.extensions.find("EXT_mesh_gpu_instancing"); it != n.extensions.end()) {
      ++instanced;
      const auto& attributes = it->second.Get("attributes");
      for (const char* a : {"TRANSLATION", "ROTATION", "SCALE"}) {
        ASSERT_TRUE(attributes.Has(a)) << a;
        EXPECT_EQ(d.accessors[std::size_t(attributes.Get(a).GetNumberAsInt())].count, 9u) << a;
      }
    }
  EXPECT_EQ(instanced, 1);
}

TEST_F(FeatureScenes, MorphedHasTargetsWeightsAndAWeightsAnimation) {
  const tinygltf::Model d = scene("morphed").document;
  ASSERT_EQ(d.meshes.size(), 1u);
  const auto& p = d.meshes[0].primitives.at(0);
  ASSERT_EQ(p.targets.size(), 2u);
  for (const auto& t : p.targets) {
    EXPECT_TRUE(t.count("POSITION") && t.count("NORMAL"));
    EXPECT_EQ(d.accessors[std::size_t(t.at("POSITION"))].count,
              d.accessors[std::size_t(p.attributes.at("POSITION"))].count);
  }
  EXPECT_EQ(d.meshes[0].weights.size(), 2u);
  ASSERT_EQ(d.animations.size(), 1u);
  EXPECT_EQ(d.animations[0].channels.at(0).target_path, "weights");
}

TEST_F(FeatureScenes, SkinnedHasASkinOfTwoJointsAndABendingJoint) {
  const tinygltf::Model d = scene("skinned").document;
  ASSERT_EQ(d.skins.size(), 1u);
  EXPECT_EQ(d.skins[0].joints.size(), 2u);
  EXPECT_GE(d.skins[0].inverseBindMatrices, 0);
  ASSERT_EQ(d.meshes.size(), 1u);
  EXPECT_EQ(d.meshes[0].primitives.size(), 3u);
  for (const auto& p : d.meshes[0].primitives)
    EXPECT_TRUE(p.attributes.count("JOINTS_0") && p.attributes.count("WEIGHTS_0"));
  ASSERT_EQ(d.animations.size(), 1u);
  EXPECT_EQ(d.animations[0].channels.at(0).target_node, d.skins[0].joints[1]);
}

}  // namespace
}  // namespace curvify::test
