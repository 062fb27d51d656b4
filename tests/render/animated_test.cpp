// Skins and morph targets drawn by the vertex shader (docs/format.md, sections 4.1 and 8.1): in
// curved space the character moves (two frames differ), and the bind pose is the static
// conversion's image (the same file with its curved skins or 4D targets removed); the same for
// the walker sample's figure and flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "../convert/skinned_tube.h"
#include "curvify/convert.h"
#include "curvify/curved_space.h"
#include "curvify/io.h"
#include "scene_builder.h"
#include "test_data.h"
#include "test_scenes.h"

namespace curvify::testing {
namespace {

namespace fs = std::filesystem;

// The largest channel difference of two images of one size.
double difference(const Image& a, const Image& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i)
    d = std::max(d, double(std::abs(a.rgba[i] - b.rgba[i])));
  return d;
}

Image render_at(const Scene& scene, const View& view, double time) {
  RenderSettings rs;
  rs.width = rs.height = 96;
  rs.samples = 1;
  rs.shading = Shading::normals;
  Renderer renderer(scene);
  return renderer.render(pose_scene(scene, time), view, rs);
}

// A converted animated scene seen through `view`: it moves (the images at t0 and t1 differ),
// and its bind pose (no animation, the morph weights 0, the file's defaults set aside, the
// joints at rest) is the image of the same file drawn statically (curved skins and 4D targets
// removed).
void expect_moves_and_binds_statically(const Scene& scene, const View& view, double t0, double t1) {
  EXPECT_GT(difference(render_at(scene, view, t0), render_at(scene, view, t1)), 0.2);
  Scene bind = scene;
  bind.document.animations.clear();
  for (auto& mesh : bind.document.meshes) std::fill(mesh.weights.begin(), mesh.weights.end(), 0.0);
  for (auto& node : bind.document.nodes) node.weights.clear();
  Scene still = bind;
  for (auto& skin : still.document.skins) skin.extensions.clear();
  for (auto& mesh : still.document.meshes)
    for (auto& p : mesh.primitives) p.targets.clear();
  EXPECT_LT(difference(render_at(bind, view, 0), render_at(still, view, 0)), 2e-3);
}

ConvertOptions fitted(Geometry g) {
  ConvertOptions options;
  options.geometry = g, options.fit_distance = 1.0, options.refine = Refine::none;
  return options;
}

struct Case {
  const char* path;  // under tests/data/glTF-Sample-Assets/Models
  double t0, t1;     // two times at which the figure differs
};

TEST(RenderAnimated, CharactersMoveAndTheBindPoseIsTheStaticImage) {
  std::string why;
  if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  const Case cases[] = {{"CesiumMan/glTF-Binary/CesiumMan.glb", 0.2, 1.0},
                        {"AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb", 0.0, 1.0}};
  for (const Case& c : cases)
    for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
      SCOPED_TRACE(std::string(c.path) + " " + std::string(geometry_name(g)));
      const fs::path file = test_data::curated() / "glTF-Sample-Assets" / "Models" / c.path;
      ASSERT_TRUE(fs::exists(file)) << file;
      Scene scene = read_scene(file);
      convert_scene(scene, fitted(g));
      const PosedScene rest = pose_scene(scene);
      const View view = default_view(rest, scene_bounds(scene, rest), std::numbers::pi / 4, 1.0);
      expect_moves_and_binds_statically(scene, view, c.t0, c.t1);
    }
}

// The walker sample (curvify-samples, docs/samples.md) through its two cameras: the figure
// walking across the museum's middle room (walk_view, half a stride apart) and the flag waving
// (flag_view, a quarter wave period apart).
TEST(RenderAnimated, TheWalkerSampleWalksAndItsFlagWaves) {
  std::string why;
  if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  const Scene source = samples::make_sample("walker");
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
    SCOPED_TRACE(geometry_name(g));
    Scene scene = source;
    convert_scene(scene, fitted(g));
    const PosedScene rest = pose_scene(scene);
    const Bounds bounds = scene_bounds(scene, rest);
    const std::pair<const char*, double> cameras[] = {{"walk_view", 0.5}, {"flag_view", 0.25}};
    for (const auto& [camera_name, dt] : cameras) {
      const std::string name = camera_name;  // clang 14 cannot capture a structured binding
      SCOPED_TRACE(name);
      const auto camera = std::find_if(rest.cameras.begin(), rest.cameras.end(),
                                       [&](const SceneCamera& c) { return c.name == name; });
      ASSERT_NE(camera, rest.cameras.end());
      expect_moves_and_binds_statically(scene, camera_view(rest, *camera, bounds), 1.0, 1.0 + dt);
    }
  }
}

// A skinned scene's pose at `time` baked into its 4D data (section 8.1 on the CPU, in double:
// every JOINTS_n/WEIGHTS_n set), and its curved skins removed: drawn statically, it is the image
// the vertex shader must draw for the skinned file at that time.
Scene baked_pose(const Scene& scene, double time) {
  Scene out = scene;
  const auto root = *curved_space::read_root(scene.document, "scene");
  const Geometry g = root.geometry;
  const std::vector<Mat4> world = curved_space::posed_world_matrices(scene, root, time);
  for (std::size_t ni = 0; ni < scene.document.nodes.size(); ++ni) {
    const tinygltf::Node& node = scene.document.nodes[ni];
    if (node.mesh < 0 || node.skin < 0) continue;
    const tinygltf::Skin& skin = scene.document.skins[std::size_t(node.skin)];
    const auto B = *curved_space::skin_inverse_bind_matrices(skin, "skin");
    std::vector<Mat4> joints;
    for (const int j : skin.joints) joints.push_back(world[std::size_t(j)]);
    for (auto& p : out.document.meshes[std::size_t(node.mesh)].primitives) {
      const Mat4 F = curved_space::primitive_frame(p).value_or(Mat4::identity());
      const Mat4 to_stored = inverse(g, Isometry{world[ni] * F}).m;
      const AccessorData& P4 = scene.accessor(p.attributes.at("_POSITION4D"));
      const AccessorData& N4 = scene.accessor(p.attributes.at("_NORMAL4D"));
      std::vector<float> positions, normals;
      for (std::size_t i = 0; i < P4.count; ++i) {
        const Influences inf = vertex_influences(scene, p, i);
        const Mat4 S =
            to_stored * curved_space::skin_matrix(joints, B, inf.joints, inf.weights) * F;
        const Point4 x = project_to_geometry(
            g, S * Vec4{P4.get(i, 0), P4.get(i, 1), P4.get(i, 2), P4.get(i, 3)});
        const Tangent4 n = normalized(
            g, project_to_tangent(
                   g, x, S * Vec4{N4.get(i, 0), N4.get(i, 1), N4.get(i, 2), N4.get(i, 3)}));
        positions.insert(positions.end(), {float(x.v.x), float(x.v.y), float(x.v.z), float(x.v.w)});
        normals.insert(normals.end(), {float(n.v.x), float(n.v.y), float(n.v.z), float(n.v.w)});
      }
      p.attributes["_POSITION4D"] =
          out.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, positions));
      p.attributes["_NORMAL4D"] =
          out.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC4, normals));
    }
  }
  for (auto& skin : out.document.skins) skin.extensions.clear();
  out.document.animations.clear();
  return out;
}

TEST(RenderAnimated, EightInfluencesAreDrawnAsTheirCpuBlend) {
  std::string why;
  if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  test::SkinnedTubeSpec spec;
  spec.joints = 8, spec.influences = 8, spec.bend = 2.5, spec.radius = 0.5;
  for (const Geometry g : {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical}) {
    SCOPED_TRACE(geometry_name(g));
    Scene scene = test::skinned_tube(spec).scene;
    convert_scene(scene, fitted(g));
    ASSERT_TRUE(scene.document.meshes[0].primitives[0].attributes.count("JOINTS_1"));
    const PosedScene rest = pose_scene(scene);
    const View view = default_view(rest, scene_bounds(scene, rest), std::numbers::pi / 3, 1.0);
    const Image drawn = render_at(scene, view, 0.5);
    EXPECT_LT(difference(drawn, render_at(baked_pose(scene, 0.5), view, 0)), 0.02);
    // The same blend without the second set of influences differs: the test sees them.
    Scene half = scene;
    for (auto& p : half.document.meshes[0].primitives) {
      p.attributes.erase("JOINTS_1");
      p.attributes.erase("WEIGHTS_1");
    }
    EXPECT_GT(difference(drawn, render_at(baked_pose(half, 0.5), view, 0)), 0.1);
  }
}

}  // namespace
}  // namespace curvify::testing
