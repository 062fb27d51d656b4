// Skins and morph targets drawn by the vertex shader (docs/format.md, sections 4.1 and 8.1): in
// curved space the character moves (two frames differ), and the bind pose is the static
// conversion's image (the same file with its curved skins or 4D targets removed).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "curvify/convert.h"
#include "curvify/curved_space.h"
#include "curvify/io.h"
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
      ConvertOptions options;
      options.geometry = g, options.fit_distance = 1.0, options.refine = Refine::none;
      convert_scene(scene, options);
      const PosedScene rest = pose_scene(scene);
      const View view = default_view(rest, scene_bounds(scene, rest), std::numbers::pi / 4, 1.0);
      // It moves.
      EXPECT_GT(difference(render_at(scene, view, c.t0), render_at(scene, view, c.t1)), 0.2);
      // The bind pose: no animation, the morph weights 0 (the file's defaults set aside), the
      // joints at rest; against the same file drawn statically.
      Scene bind = scene;
      bind.document.animations.clear();
      for (auto& mesh : bind.document.meshes)
        std::fill(mesh.weights.begin(), mesh.weights.end(), 0.0);
      for (auto& node : bind.document.nodes) node.weights.clear();
      Scene still = bind;
      for (auto& skin : still.document.skins) skin.extensions.clear();
      for (auto& mesh : still.document.meshes)
        for (auto& p : mesh.primitives) p.targets.clear();
      EXPECT_LT(difference(render_at(bind, view, 0), render_at(still, view, 0)), 2e-3);
    }
}

}  // namespace
}  // namespace curvify::testing
