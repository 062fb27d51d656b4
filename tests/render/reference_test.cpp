// Regression images: a few sample assets converted in-process (no refinement, fixed radius) and
// rendered small as curvify-view would (default view, auto exposure, ACES filmic), compared with
// stored references through OpenImageIO's compare. Regenerate the
// references after an intended change with CURVIFY_UPDATE_REFERENCES=1 (and look at them).
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "curvify/convert.h"
#include "curvify/io.h"
#include "test_data.h"
#include "test_scenes.h"

namespace curvify::testing {
namespace {

namespace fs = std::filesystem;

struct Sample {
  const char* name;
  const char* path;  // under tests/data/glTF-Sample-Assets/Models
  Geometry geometry;
  double radius;  // source units
  Shading shading;
};

void PrintTo(const Sample& s, std::ostream* os) {
  *os << s.name;
}

class Reference : public ::testing::TestWithParam<Sample> {};

TEST_P(Reference, MatchesTheStoredImage) {
  const Sample& sample = GetParam();
  std::string why;
  if (!gl_available(why)) GTEST_SKIP() << "no EGL display / OpenGL 3.3 context: " << why;
  const fs::path file = test_data::curated() / "glTF-Sample-Assets" / "Models" / sample.path;
  ASSERT_TRUE(fs::exists(file)) << file;

  Scene scene = read_scene(file);
  ConvertOptions options;
  options.geometry = sample.geometry;
  options.radius = sample.radius;
  options.refine = Refine::none;
  convert_scene(scene, options);
  const PosedScene posed = pose_scene(scene);
  const View view = default_view(posed, scene_bounds(scene, posed), std::numbers::pi / 4, 1.0);
  RenderSettings rs;
  rs.width = rs.height = 128;
  rs.samples = 4;
  rs.shading = sample.shading;
  rs.tone_map = ToneMap::aces_filmic;  // as curvify-view writes PNG: auto exposure, ACES filmic
  Renderer renderer(scene);
  rs.exposure = auto_exposure(renderer, posed, view, rs);
  const Image image = renderer.render(posed, view, rs);

  const fs::path reference = fs::path(CURVIFY_SOURCE_DIR) / "tests" / "render" / "references" /
                             (std::string(sample.name) + ".png");
  if (std::getenv("CURVIFY_UPDATE_REFERENCES")) {
    fs::create_directories(reference.parent_path());
    write_image(image, reference);
    GTEST_SKIP() << "reference written: " << reference;
  }
  ASSERT_TRUE(fs::exists(reference)) << reference << " is missing (CURVIFY_UPDATE_REFERENCES=1)";
  const fs::path rendered =
      fs::temp_directory_path() / ("curvify-" + std::string(sample.name) + ".png");
  write_image(image, rendered);  // through the same 8-bit sRGB path as the reference
  OIIO::ImageBuf a(rendered.string()), b(reference.string());
  const auto result = OIIO::ImageBufAlgo::compare(a, b, /*failthresh=*/0.1f, /*warnthresh=*/0.02f);
  fs::remove(rendered);
  ASSERT_FALSE(result.error) << a.geterror() << b.geterror();
  // Rasterization may move an edge pixel; allow 0.5% of pixels over 0.1, a small mean error.
  EXPECT_LE(result.nfail, 128u * 128u / 200)
      << sample.name << ": " << result.nfail << " pixels off";
  EXPECT_LT(result.meanerror, 0.01) << sample.name;
}

INSTANTIATE_TEST_SUITE_P(
    Samples, Reference,
    ::testing::Values(
        Sample{"cesium_man_euclidean", "CesiumMan/glTF-Binary/CesiumMan.glb", Geometry::euclidean,
               2, Shading::lit},
        Sample{"cesium_man_hyperbolic", "CesiumMan/glTF-Binary/CesiumMan.glb", Geometry::hyperbolic,
               2, Shading::lit},
        Sample{"cesium_man_elliptic", "CesiumMan/glTF-Binary/CesiumMan.glb", Geometry::elliptic, 4,
               Shading::lit},
        Sample{"vertex_colors_hyperbolic", "BoxVertexColors/glTF/BoxVertexColors.gltf",
               Geometry::hyperbolic, 1, Shading::unlit},
        Sample{"primitive_modes_spherical", "MeshPrimitiveModes/glTF/MeshPrimitiveModes.gltf",
               Geometry::spherical, 3, Shading::unlit},
        Sample{"lamp_hyperbolic", "LightsPunctualLamp/glTF/LightsPunctualLamp.gltf",
               Geometry::hyperbolic, 1, Shading::lit},
        Sample{"spheres_elliptic_normals",
               "MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb",
               Geometry::elliptic, 10, Shading::normals}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace curvify::testing
