// curvify inspect: the checks hold on converted scenes and fail on corrupted ones; the
// distortion report matches what the exponential map must do on a hand-made triangle.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "curvify/convert.h"
#include "curvify/inspect.h"
#include "curvify/io.h"
#include "scene_builder.h"
#include "test_paths.h"

namespace curvify {
namespace {

namespace fs = std::filesystem;

Scene converted_lattice(Geometry g, Placement placement) {
  Scene scene = samples::make_sample("lattice");
  ConvertOptions options;
  options.geometry = g;
  options.placement = placement;
  options.radius = 3.0;
  convert_scene(scene, options);
  return scene;
}

InspectCheck check_named(const InspectReport& report, const std::string& name) {
  for (const auto& c : report.checks)
    if (c.name == name) return c;
  throw std::runtime_error("no check " + name);
}

int first_attribute(const Scene& scene, const char* name) {
  return scene.document.meshes.at(0).primitives.at(0).attributes.at(name);
}

class InspectGeometry : public ::testing::TestWithParam<std::tuple<Geometry, Placement>> {};

TEST_P(InspectGeometry, ConvertedScenePasses) {
  const auto [g, placement] = GetParam();
  Scene scene = converted_lattice(g, placement);
  const InspectReport report = inspect_scene(scene);
  for (const auto& c : report.checks)
    EXPECT_TRUE(c.passed) << c.name << ": " << c.worst << " " << c.max_error;
  EXPECT_EQ(report.geometry, g);
  EXPECT_DOUBLE_EQ(report.radius, 3.0);
  EXPECT_GT(check_named(report, "points_on_manifold").checked, 0u);
  EXPECT_GT(check_named(report, "placement_rule").checked, 0u);
  EXPECT_GT(check_named(report, "tolerance").checked, 0u);
  EXPECT_EQ(report.counts.at("nodes"), scene.document.nodes.size());
}

TEST_P(InspectGeometry, PointOffTheManifoldFails) {
  const auto [g, placement] = GetParam();
  Scene scene = converted_lattice(g, placement);
  AccessorData& p4 = scene.accessor(first_attribute(scene, "_POSITION4D"));
  // Displaced (not only rescaled: in the embedding, p and 1.01 p draw the same point).
  p4.set(5, 0, p4.get(5, 0) + 0.05);
  p4.set(5, 3, p4.get(5, 3) * 1.01);
  const InspectReport report = inspect_scene(scene);
  EXPECT_FALSE(report.passed());
  const InspectCheck& manifold = check_named(report, "points_on_manifold");
  EXPECT_FALSE(manifold.passed);
  EXPECT_EQ(manifold.failures, 1u);
  EXPECT_NE(manifold.worst.find("vertex 5"), std::string::npos) << manifold.worst;
  EXPECT_FALSE(check_named(report, "placement_rule").passed);
}

TEST_P(InspectGeometry, NodeMatrixThatIsNoIsometryFails) {
  const auto [g, placement] = GetParam();
  Scene scene = converted_lattice(g, placement);
  tinygltf::Node& node = scene.document.nodes.at(7);
  tinygltf::Value::Object ext =
      node.extensions.at("CURVIFY_curved_space").Get<tinygltf::Value::Object>();
  tinygltf::Value::Array m = ext.at("matrix").Get<tinygltf::Value::Array>();
  m[0] = tinygltf::Value(m[0].GetNumberAsDouble() * 1.1);
  ext["matrix"] = tinygltf::Value(m);
  node.extensions["CURVIFY_curved_space"] = tinygltf::Value(ext);
  const InspectReport report = inspect_scene(scene);
  const InspectCheck& isometries = check_named(report, "node_isometries");
  EXPECT_FALSE(isometries.passed);
  EXPECT_EQ(isometries.failures, 1u);
  EXPECT_NE(isometries.worst.find("node 7"), std::string::npos) << isometries.worst;
  EXPECT_FALSE(report.passed());
}

TEST_P(InspectGeometry, MovedFallbackBreaksThePlacementRule) {
  const auto [g, placement] = GetParam();
  Scene scene = converted_lattice(g, placement);
  AccessorData& P = scene.accessor(first_attribute(scene, "POSITION"));
  P.set(2, 0, P.get(2, 0) + 0.01);
  const InspectReport report = inspect_scene(scene);
  EXPECT_FALSE(check_named(report, "placement_rule").passed);
  EXPECT_TRUE(check_named(report, "points_on_manifold").passed);
}

// The extension's objects against docs/curved_space.schema.json: what the converter writes
// validates; a malformed node matrix, primitive frame or attribute map fails, named by place.
TEST_P(InspectGeometry, ExtensionObjectsValidateAgainstTheSchema) {
  const auto [g, placement] = GetParam();
  {
    const Scene scene = converted_lattice(g, placement);
    const InspectCheck schema = check_named(inspect_scene(scene), "schema");
    EXPECT_TRUE(schema.passed) << schema.worst;
    std::size_t primitives = 0;
    for (const auto& mesh : scene.document.meshes) primitives += mesh.primitives.size();
    // The root, every node that has an extension object, and every primitive's attributes.
    EXPECT_GE(schema.checked, 1 + primitives);
  }
  struct Breakage {
    const char* expected_place;
    std::function<void(Scene&)> apply;
  };
  const std::vector<Breakage> breakages = {
      {"nodes[3].extensions.CURVIFY_curved_space.matrix",
       [](Scene& s) {
         tinygltf::Value::Object ext = s.document.nodes.at(3)
                                           .extensions.at("CURVIFY_curved_space")
                                           .Get<tinygltf::Value::Object>();
         ext["matrix"] = tinygltf::Value(tinygltf::Value::Array(15, tinygltf::Value(1.0)));
         s.document.nodes.at(3).extensions["CURVIFY_curved_space"] = tinygltf::Value(ext);
       }},
      {"meshes[0].primitives[0].extensions.CURVIFY_curved_space.frame",
       [](Scene& s) {
         tinygltf::Value::Object ext;
         ext["frame"] = tinygltf::Value(std::string("identity"));
         s.document.meshes.at(0).primitives.at(0).extensions["CURVIFY_curved_space"] =
             tinygltf::Value(ext);
       }},
      {"meshes[1].primitives[0].attributes",
       [](Scene& s) { s.document.meshes.at(1).primitives.at(0).attributes.erase("_POSITION4D"); }},
  };
  for (const Breakage& b : breakages) {
    SCOPED_TRACE(b.expected_place);
    Scene scene = converted_lattice(g, placement);
    b.apply(scene);
    const InspectCheck schema = check_named(inspect_scene(scene), "schema");
    EXPECT_FALSE(schema.passed);
    EXPECT_EQ(schema.failures, 1u);
    EXPECT_EQ(schema.worst.rfind(b.expected_place, 0), 0u) << schema.worst;
  }
}

void set_root_field(Scene& scene, const char* key, tinygltf::Value value) {
  auto& root = scene.document.extensions.at("CURVIFY_curved_space");
  tinygltf::Value::Object o = root.Get<tinygltf::Value::Object>();
  o[key] = std::move(value);
  root = tinygltf::Value(o);
}

TEST_P(InspectGeometry, TighterToleranceThanDeliveredFails) {
  const auto [g, placement] = GetParam();
  Scene scene = converted_lattice(g, placement);
  set_root_field(scene, "tolerance", tinygltf::Value(1e-9));
  // Flat triangles have no deviation: in Euclidean space any tolerance holds.
  EXPECT_EQ(check_named(inspect_scene(scene), "tolerance").passed, g == Geometry::euclidean);
}

TEST_P(InspectGeometry, FlippedNormalsFailTheDirectionCheck) {
  const auto [g, placement] = GetParam();
  Scene scene = converted_lattice(g, placement);
  EXPECT_TRUE(check_named(inspect_scene(scene), "normal_direction").passed);
  EXPECT_GT(check_named(inspect_scene(scene), "normal_direction").checked, 0u);
  AccessorData& n4 = scene.accessor(first_attribute(scene, "_NORMAL4D"));
  for (std::size_t i = 0; i < n4.count; ++i)
    for (int c = 0; c < 4; ++c) n4.set(i, c, -n4.get(i, c));
  const InspectReport report = inspect_scene(scene);
  EXPECT_FALSE(check_named(report, "normal_direction").passed);
  EXPECT_FALSE(check_named(report, "normal_rule").passed);
  EXPECT_TRUE(check_named(report, "normals_tangent_unit").passed);
}

// A version 2 file must hold the normals of the ported surface; parallel-transported normals
// (version 1's rule) fail it, and pass once the file says it is version 1. Object placement:
// every primitive's normals are ported around its node's origin, so X = POSITION / R.
TEST(Inspect, TransportedNormalsAreVersionOne) {
  for (const Geometry g :
       {Geometry::euclidean, Geometry::elliptic, Geometry::spherical, Geometry::hyperbolic}) {
    SCOPED_TRACE(geometry_name(g));
    Scene scene = converted_lattice(g, Placement::object);
    const auto& root = scene.document.extensions.at("CURVIFY_curved_space");
    const double R = root.Get("radius").GetNumberAsDouble();
    EXPECT_EQ(root.Get("version").GetNumberAsDouble(), double(curved_space::kVersion));
    std::set<int> done;
    for (const auto& mesh : scene.document.meshes)
      for (const auto& prim : mesh.primitives) {
        if (!prim.attributes.count("_NORMAL4D") ||
            !done.insert(prim.attributes.at("_NORMAL4D")).second)
          continue;
        Isometry frame_inverse;
        if (const auto e = prim.extensions.find("CURVIFY_curved_space");
            e != prim.extensions.end()) {
          Isometry f;
          for (int i = 0; i < 16; ++i)
            f.m.m[std::size_t(i)] = e->second.Get("frame").Get(i).GetNumberAsDouble();
          frame_inverse = inverse(g, f);
        }
        const AccessorData& P = scene.accessor(prim.attributes.at("POSITION"));
        const AccessorData& N = scene.accessor(prim.attributes.at("NORMAL"));
        AccessorData& n4 = scene.accessor(prim.attributes.at("_NORMAL4D"));
        for (std::size_t i = 0; i < n4.count; ++i) {
          const Vec3 x{P.get(i, 0), P.get(i, 1), P.get(i, 2)},
              n{N.get(i, 0), N.get(i, 1), N.get(i, 2)};
          const Vec4 t =
              frame_inverse.m * transport_from_origin(g, exp_map(g, x / R), normalize(n)).v;
          for (int c = 0; c < 4; ++c)
            n4.set(i, c, c == 0 ? t.x : c == 1 ? t.y : c == 2 ? t.z : t.w);
        }
      }
    EXPECT_EQ(check_named(inspect_scene(scene), "normal_rule").passed, g == Geometry::euclidean);
    set_root_field(scene, "version", tinygltf::Value(1));
    EXPECT_TRUE(check_named(inspect_scene(scene), "normal_rule").passed);
    set_root_field(scene, "version", tinygltf::Value(curved_space::kVersion + 1));
    EXPECT_THROW(inspect_scene(scene), Error);
  }
}

TEST_P(InspectGeometry, ClosedInputMeshesStayClosed) {
  const auto [g, placement] = GetParam();
  const Scene input = samples::make_sample("lattice");
  Scene scene = converted_lattice(g, placement);
  InspectOptions options;
  options.reference = &input;
  const InspectCheck closed = check_named(inspect_scene(scene, options), "closed_meshes");
  EXPECT_TRUE(closed.passed) << closed.worst;
  EXPECT_GT(closed.checked, 0u) << "the lattice has closed meshes";
  // Without a reference the check does not run.
  EXPECT_THROW(check_named(inspect_scene(scene), "closed_meshes"), std::runtime_error);
  // Opening one: the first triangle of the first mesh is dropped.
  auto& prim = scene.document.meshes.at(0).primitives.at(0);
  std::vector<std::uint32_t> idx = scene.accessor(prim.indices).to_indices();
  idx.erase(idx.begin(), idx.begin() + 3);
  scene.accessor(prim.indices) = AccessorData::from_indices(idx);
  scene.document.accessors[std::size_t(prim.indices)].count = idx.size();
  const InspectCheck opened = check_named(inspect_scene(scene, options), "closed_meshes");
  EXPECT_FALSE(opened.passed);
  EXPECT_GE(opened.max_error, 3.0) << "three edges lost their second triangle";
}

INSTANTIATE_TEST_SUITE_P(
    AllGeometries, InspectGeometry,
    ::testing::Combine(::testing::Values(Geometry::euclidean, Geometry::elliptic,
                                         Geometry::spherical, Geometry::hyperbolic),
                       ::testing::Values(Placement::object, Placement::world)));

TEST(Inspect, EuclideanFileIsNotCurved) {
  const Scene scene = samples::make_sample("lattice");
  EXPECT_THROW(inspect_scene(scene), Error);
}

// One triangle with a corner at the origin: the exponential map keeps radial lengths and the
// angle at the origin; the tangential edge stretches in hyperbolic and shrinks in elliptic space.
TEST(Inspect, DistortionOfATriangleAtTheOrigin) {
  for (Geometry g : {Geometry::hyperbolic, Geometry::elliptic}) {
    samples::SceneBuilder b("triangle");
    Scene& scene = b.scene();
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    prim.attributes["POSITION"] =
        scene.add_accessor(AccessorData::from_floats(TINYGLTF_TYPE_VEC3, positions));
    tinygltf::Mesh mesh;
    mesh.primitives.push_back(prim);
    scene.document.meshes.push_back(mesh);
    b.node("triangle", 0, {0, 0, 0});
    ConvertOptions options;
    options.geometry = g;
    options.radius = 1.0;
    options.refine = Refine::none;
    convert_scene(scene, options);
    const InspectReport report = inspect_scene(scene);
    EXPECT_TRUE(report.passed());
    const Distortion& d = report.distortion;
    EXPECT_EQ(d.triangles, 1u);
    EXPECT_EQ(d.edges, 3u);
    // Tangential edge between exp(e_x) and exp(e_y): cosh d = cosh^2 1 (H), cos d = cos^2 1 (E).
    const double curved = g == Geometry::hyperbolic ? std::acosh(std::cosh(1.0) * std::cosh(1.0))
                                                    : std::acos(std::cos(1.0) * std::cos(1.0));
    const double ratio = curved / std::sqrt(2.0);
    if (g == Geometry::hyperbolic) {
      EXPECT_NEAR(d.min_length_ratio, 1.0, 1e-6);
      EXPECT_NEAR(d.max_length_ratio, ratio, 1e-6);
      EXPECT_GT(d.max_length_ratio, 1.0);
    } else {
      EXPECT_NEAR(d.max_length_ratio, 1.0, 1e-6);
      EXPECT_NEAR(d.min_length_ratio, ratio, 1e-6);
      EXPECT_LT(d.min_length_ratio, 1.0);
    }
    EXPECT_NEAR(d.mean_length_ratio, (2.0 + ratio) / 3.0, 1e-6);
    // The right angle at the origin stays right; the other two change.
    EXPECT_GT(d.max_angle_change, 1.0);
  }
}

TEST(Inspect, JsonReport) {
  const InspectReport report =
      inspect_scene(converted_lattice(Geometry::hyperbolic, Placement::object));
  const auto j = nlohmann::json::parse(report_to_json(report));
  EXPECT_EQ(j.at("geometry"), "hyperbolic");
  EXPECT_EQ(j.at("passed"), true);
  EXPECT_EQ(j.at("checks").size(), report.checks.size());
  EXPECT_EQ(j.at("counts").at("nodes"), report.counts.at("nodes"));
  EXPECT_TRUE(j.at("distortion").contains("max_deviation"));
}

// The tool: exit 0 on a good file, 2 on a corrupted one, 3 on a file that is not curved
// (docs/exit-codes.md).
class InspectTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("curvify-inspect-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run(const std::string& args) {
    const std::string command = std::string(CURVIFY_INSPECT_BIN) + " " + args + " > " +
                                (dir_ / "out.txt").string() + " 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  fs::path dir_;
};

TEST_F(InspectTool, ExitCodes) {
  Scene good = converted_lattice(Geometry::hyperbolic, Placement::object);
  write_scene(good, dir_ / "good.glb");
  Scene bad = good;
  AccessorData& p4 = bad.accessor(first_attribute(bad, "_POSITION4D"));
  p4.set(0, 3, p4.get(0, 3) + 0.5);
  write_scene(bad, dir_ / "bad.glb");
  write_scene(samples::make_sample("lattice"), dir_ / "flat.glb");
  EXPECT_EQ(run((dir_ / "good.glb").string()), 0);
  EXPECT_EQ(run((dir_ / "bad.glb").string()), 2);
  EXPECT_EQ(run((dir_ / "flat.glb").string()), 3);
  EXPECT_EQ(run((dir_ / "missing.glb").string()), 3);
  EXPECT_EQ(run("--json " + (dir_ / "good.glb").string() + " " + (dir_ / "bad.glb").string()), 2);
  std::ifstream in(dir_ / "out.txt");
  std::string line;
  int records = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_TRUE(j.contains("passed"));
    ++records;
  }
  EXPECT_EQ(records, 2);
}

TEST_F(InspectTool, ReferenceChecksClosedMeshes) {
  write_scene(converted_lattice(Geometry::elliptic, Placement::world), dir_ / "good.glb");
  write_scene(samples::make_sample("lattice"), dir_ / "flat.glb");
  const std::string good = (dir_ / "good.glb").string(), flat = (dir_ / "flat.glb").string();
  EXPECT_EQ(run(good + " --reference " + flat), 0);
  std::ifstream in(dir_ / "out.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("closed_meshes"), std::string::npos) << text;
  EXPECT_EQ(run(good + " " + good + " --reference " + flat), 1) << "one FILE with --reference";
  EXPECT_EQ(run(good + " --reference " + (dir_ / "missing.glb").string()), 3);
}

// Usage errors exit 1, like every curvify tool (docs/exit-codes.md), not CLI11's own codes
// (106 for a missing argument, 109 for an unknown option).
TEST_F(InspectTool, UsageErrorsExitOne) {
  EXPECT_EQ(run(""), 1);
  EXPECT_EQ(run("--no-such-option x.glb"), 1);
  EXPECT_EQ(run("--float-tolerance abc x.glb"), 1);
  EXPECT_EQ(run("--help"), 0);
  EXPECT_EQ(run("--version"), 0);
}

}  // namespace
}  // namespace curvify
