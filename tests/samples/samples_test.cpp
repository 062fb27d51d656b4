// The bundled sample scenes in samples/: the generator reproduces them byte for byte, and each
// has what a demo world needs (materials, cameras, lights; a texture among the set; the space
// scene's camera path).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "curvify/io.h"
#include "test_paths.h"

namespace curvify::test {
namespace {

namespace fs = std::filesystem;

const char* const kSamples[] = {"lattice", "lego", "museum", "space", "walker"};

fs::path committed(const std::string& name) {
  return fs::path(CURVIFY_SOURCE_DIR) / "samples" / (name + ".glb");
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One run of the generator into a fresh folder, shared by the tests of this binary.
class Samples : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("curvify-samples-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const std::string command = "'" + std::string(CURVIFY_SAMPLES_TOOL) + "' '" + dir_.string() +
                                "' > '" + (dir_.string() + ".log") + "' 2>&1";
    const int status = std::system(command.c_str());
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    fs::remove(dir_.string() + ".log");
  }
  static fs::path dir_;
  static int exit_code_;
};
fs::path Samples::dir_;
int Samples::exit_code_ = -1;

TEST_F(Samples, GeneratorReproducesTheCommittedFilesByteForByte) {
  ASSERT_EQ(exit_code_, 0) << bytes(dir_.string() + ".log");
  for (const char* name : kSamples) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::exists(committed(name)))
        << committed(name) << " is missing: run scripts/make_samples.sh";
    const std::string fresh = bytes(dir_ / (std::string(name) + ".glb"));
    ASSERT_FALSE(fresh.empty());
    EXPECT_TRUE(fresh == bytes(committed(name)))
        << committed(name) << " differs from what curvify-samples writes now: run "
        << "scripts/make_samples.sh BUILD_DIR and commit samples/";
  }
}

TEST_F(Samples, EachHasMaterialsCamerasAndLightsAndOneHasATexture) {
  int textured = 0;
  for (const char* name : kSamples) {
    SCOPED_TRACE(name);
    const Scene scene = read_scene(committed(name));
    const tinygltf::Model& d = scene.document;
    EXPECT_FALSE(d.materials.empty());
    EXPECT_FALSE(d.cameras.empty());
    EXPECT_FALSE(d.lights.empty());  // KHR_lights_punctual
    EXPECT_GT(d.meshes.size(), 1u);
    EXPECT_LT(fs::file_size(committed(name)), 2u << 20) << "samples stay small for the repository";
    bool camera_on_a_node = false, light_on_a_node = false;
    for (const auto& node : d.nodes) {
      camera_on_a_node |= node.camera >= 0;
      const auto light = node.extensions.find("KHR_lights_punctual");
      light_on_a_node |= light != node.extensions.end() && light->second.Has("light");
    }
    EXPECT_TRUE(camera_on_a_node);
    EXPECT_TRUE(light_on_a_node);
    if (!d.textures.empty() && !d.images.empty()) ++textured;
  }
  EXPECT_GE(textured, 1);
}

TEST_F(Samples, SpaceHasACameraPath) {
  const Scene scene = read_scene(committed("space"));
  const tinygltf::Model& d = scene.document;
  ASSERT_FALSE(d.animations.empty());
  bool moves_a_camera = false;
  for (const auto& animation : d.animations)
    for (const auto& channel : animation.channels)
      if (channel.target_path == "translation" && channel.target_node >= 0 &&
          d.nodes[std::size_t(channel.target_node)].camera >= 0)
        moves_a_camera = true;
  EXPECT_TRUE(moves_a_camera);
}

}  // namespace
}  // namespace curvify::test
