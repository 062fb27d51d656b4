// The converter on inputs that read but are hostile: 100,000-deep node chains, zero-length
// and NaN normals, huge coordinates, transforms that overflow, refinement past the triangle
// limit. Each converts to finite output or stops with one line naming the file; in bounded
// time, without a stack overflow.
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "curvify/convert.h"
#include "curvify/inspect.h"
#include "reliability_support.h"

namespace curvify::reliability {
namespace {

// The first non-finite float value of the converted scene ("" when there is none).
std::string first_non_finite(const Scene& scene) {
  for (std::size_t i = 0; i < scene.data.size(); ++i) {
    const AccessorData& d = scene.data[i];
    if (d.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT) continue;
    for (std::size_t k = 0; k < d.bytes.size() / 4; ++k) {
      float v;
      std::memcpy(&v, d.bytes.data() + 4 * k, 4);
      if (!std::isfinite(v))
        return "accessors[" + std::to_string(i) + "] value " + std::to_string(k) + " is " +
               std::to_string(v);
    }
  }
  return "";
}

class HostileConvert : public ::testing::Test {
 protected:
  Scene read(const json& j, const std::string& name = "in.gltf") {
    write_text(dir_ / name, j.dump());
    return read_scene(dir_ / name);
  }
  // Converts; returns the Error's message ("" on success, after checking the output is
  // finite and writes and reads back; output_ok says whether all that held).
  std::string convert(Scene& scene, const ConvertOptions& o) {
    output_ok_ = false;
    try {
      convert_scene(scene, o);
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_EQ(m.rfind(scene.source.string(), 0), 0u) << "does not name the file: " << m;
      return m;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "an exception that is not curvify::Error: " << e.what();
      return "(not an Error)";
    }
    non_finite_ = first_non_finite(scene);
    EXPECT_EQ(non_finite_, "") << "converted without an error, but not finite";
    if (!non_finite_.empty()) return "";
    EXPECT_NO_THROW(write_scene(scene, dir_ / "out.glb"));
    EXPECT_EQ(read_error(dir_ / "out.glb"), "");
    output_ok_ = true;
    return "";
  }
  void expect_finite_output() {
    EXPECT_TRUE(output_ok_) << "no output was written and read back";
    EXPECT_EQ(non_finite_, "");
  }
  TempDir dir_;
  bool output_ok_ = false;
  std::string non_finite_;
};

json chain(std::size_t n, double scale = 1) {
  json j = triangle_gltf();
  json nodes = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    json node = {{"translation", {0.001, 0.0005, 0}}, {"scale", {scale, scale, scale}}};
    if (i + 1 < n) node["children"] = {i + 1};
    nodes.push_back(std::move(node));
  }
  nodes[n - 1]["mesh"] = 0;
  j["nodes"] = std::move(nodes);
  return j;
}

TEST_F(HostileConvert, HundredThousandDeepNodeChain) {
  // The converter walks nodes with a stack of its own (placement.cpp), not by recursion.
  for (const Placement placement : {Placement::object, Placement::world}) {
    Scene scene = read(chain(100000));
    ConvertOptions o;
    o.placement = placement;
    Stopwatch time;
    EXPECT_EQ(convert(scene, o), "") << placement_name(placement);
    expect_finite_output();
    EXPECT_LT(time.seconds(), hang_bound(120)) << placement_name(placement);
  }
}

TEST_F(HostileConvert, InspectorWalksAHundredThousandDeepChain) {
  // curvify-inspect once recursed per node level and overflowed the stack here (SIGSEGV).
  Scene scene = read(chain(100000));
  ConvertOptions o;
  o.placement = Placement::object;
  ASSERT_EQ(convert(scene, o), "");
  Stopwatch time;
  const InspectReport report = inspect_scene(scene);
  EXPECT_LT(time.seconds(), hang_bound(120));
  std::map<std::string, std::size_t> checked;
  for (const InspectCheck& check : report.checks) checked[check.name] = check.checked;
  EXPECT_EQ(checked["node_isometries"], 100000u);
  // The triangle hangs below the deepest node: its 3 vertices are checked only if the walk
  // got there.
  EXPECT_EQ(checked["placement_rule"], 3u);
}

TEST_F(HostileConvert, NodeScalesThatOverflowToInfinity) {
  // 400 nodes of scale 10: the world scale is 1e400, beyond double. Both placements stop with
  // one line naming the first node whose world transform overflows.
  for (const Placement placement : {Placement::object, Placement::world}) {
    Scene scene = read(chain(400, 10));
    ConvertOptions o;
    o.placement = placement;
    EXPECT_CONTAINS(convert(scene, o), "world transform is not finite")
        << placement_name(placement);
  }
}

TEST_F(HostileConvert, ZeroLengthNormals) {
  const float zero[3] = {0, 0, 0};
  for (const Geometry g :
       {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical, Geometry::euclidean}) {
    Scene scene = read(triangle_gltf(triangle_buffer(zero)));
    ConvertOptions o;
    o.geometry = g;
    EXPECT_EQ(convert(scene, o), "") << geometry_name(g);
    expect_finite_output();
  }
}

TEST_F(HostileConvert, NanNormals) {
  // The reader keeps NaN normals (they are not positions); the converter replaces them and
  // converts the file: no NaN reaches the 4D data.
  const float nan[3] = {std::numeric_limits<float>::quiet_NaN(), 0, 1};
  Scene scene = read(triangle_gltf(triangle_buffer(nan)));
  const std::string e = convert(scene, ConvertOptions{});
  EXPECT_EQ(e, "");
  expect_finite_output();
}

std::vector<std::uint8_t> scaled_triangle(float s) {
  auto b = triangle_buffer();
  for (std::size_t k = 0; k < 9; ++k) {
    float v;
    std::memcpy(&v, b.data() + 4 * k, 4);
    v *= s;
    std::memcpy(b.data() + 4 * k, &v, 4);
  }
  return b;
}

TEST_F(HostileConvert, HugeCoordinates) {
  // 1e30: finite floats whose squares are not. The fitted radius scales them down: finite
  // output, or an error that says why.
  json j = triangle_gltf(scaled_triangle(1e30f));
  j["accessors"][0]["max"] = {1e30, 1e30, 0};
  for (const Geometry g :
       {Geometry::hyperbolic, Geometry::elliptic, Geometry::spherical, Geometry::euclidean}) {
    Scene scene = read(j);
    ConvertOptions o;
    o.geometry = g;
    const std::string e = convert(scene, o);
    if (e.empty())
      expect_finite_output();
    else
      EXPECT_CONTAINS(e, "too large") << geometry_name(g);
  }
}

TEST_F(HostileConvert, FarOutsideAnExplicitRadius) {
  // Hyperbolic cosh(1000) overflows double: the file is refused, naming the primitive and the
  // reason, not written with infinities that no reader takes back.
  json j = triangle_gltf(scaled_triangle(1000));
  j["accessors"][0]["max"] = {1000, 1000, 0};
  Scene scene = read(j);
  ConvertOptions o;
  o.radius = 1;
  o.refine = Refine::none;
  const std::string e = convert(scene, o);
  EXPECT_CONTAINS(e, "meshes[0].primitives[0]: coordinates too large to port");
  EXPECT_CONTAINS(e, "radius 1)");
}

TEST_F(HostileConvert, HugeMorphTargetsAndNodeScales) {
  // Finite float data that a node scale of 1e10 pushes past float's range once baked (object
  // placement bakes scale): first POSITION itself, then only a morph target's POSITION deltas.
  json j = triangle_gltf(scaled_triangle(1e30f));
  j["accessors"][0]["max"] = {1e30, 1e30, 0};
  j["nodes"][0]["scale"] = {1e10, 1e10, 1e10};
  Scene scene = read(j);
  EXPECT_CONTAINS(convert(scene, ConvertOptions{}), "POSITION 1 exceeds float's range");

  std::vector<std::uint8_t> buffer = triangle_buffer();
  buffer.resize(80);  // 4-byte alignment for the deltas
  const auto huge = scaled_triangle(1e30f);
  buffer.insert(buffer.end(), huge.begin(), huge.begin() + 36);
  j = triangle_gltf(buffer);
  j["nodes"][0]["scale"] = {1e10, 1e10, 1e10};
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 36}});
  j["accessors"].push_back(
      {{"bufferView", 3}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  j["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 3}}};
  Scene morphed = read(j);
  EXPECT_CONTAINS(convert(morphed, ConvertOptions{}),
                  "morph target 0 POSITION 1 exceeds float's range");
}

TEST_F(HostileConvert, RefinementStopsAtTheTriangleLimit) {
  json j = triangle_gltf(scaled_triangle(10));
  j["accessors"][0]["max"] = {10, 10, 0};
  Scene scene = read(j);
  ConvertOptions o;
  o.radius = 1;
  o.tolerance = 1e-6;
  o.max_triangles = 1000;
  Stopwatch time;
  EXPECT_CONTAINS(convert(scene, o), "1000");
  EXPECT_LT(time.seconds(), hang_bound(30));
}

TEST_F(HostileConvert, DegenerateTrianglesAndEmptyScenes) {
  auto b = triangle_buffer();
  std::memcpy(b.data() + 12, b.data(), 12);  // vertex 1 = vertex 0
  Scene scene = read(triangle_gltf(b));
  EXPECT_EQ(convert(scene, ConvertOptions{}), "");
  expect_finite_output();
  write_text(dir_ / "empty.obj", "");
  Scene empty = read_scene(dir_ / "empty.obj");
  ConvertOptions o;
  o.radius = 1;
  EXPECT_EQ(convert(empty, o), "");
}

TEST_F(HostileConvert, SceneRootsThatAreChildrenOrListedTwice) {
  // glTF wants scene.nodes to be distinct roots; the reader lets such files through (merely
  // unusual), and the converter converts them in both placements, with finite output.
  json j = triangle_gltf();
  j["nodes"] = json::parse(R"([{"children": [1], "translation": [0.5, 0, 0]}, {"mesh": 0}])");
  for (const json& roots : {json{0, 1}, json{0, 0}, json{1}}) {
    j["scenes"][0]["nodes"] = roots;
    for (const Placement placement : {Placement::object, Placement::world}) {
      Scene scene = read(j);
      ConvertOptions o;
      o.placement = placement;
      const std::string e = convert(scene, o);
      EXPECT_EQ(e, "") << "roots " << roots.dump();
      expect_finite_output();
    }
  }
}

TEST_F(HostileConvert, InstancingAttributesOfTheWrongType) {
  // Found by the convert fuzzer (inputs/convert/instancing-scale-vec2.glb): an
  // EXT_mesh_gpu_instancing SCALE of VEC2 was read as VEC3, past the end of each element.
  // Accessor 3 is a VEC2 of 4 elements; accessor 1 (the normals) a VEC3.
  json j = triangle_gltf();
  j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  j["accessors"].push_back(
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}});
  for (const auto& [name, accessor, what] :
       {std::tuple{"SCALE", 3, "attribute SCALE (accessors[3]) has 2 components, not 3"},
        std::tuple{"ROTATION", 1, "attribute ROTATION (accessors[1]) has 3 components, not 4"},
        std::tuple{"TRANSLATION", 3,
                   "attribute TRANSLATION (accessors[3]) has 2 components, not 3"}}) {
    j["nodes"][0]["extensions"] = {
        {"EXT_mesh_gpu_instancing", {{"attributes", {{name, accessor}}}}}};
    Scene scene = read(j);
    const std::string e = convert(scene, ConvertOptions{});
    EXPECT_CONTAINS(e, "EXT_mesh_gpu_instancing: " + std::string(what));
  }
  // The right types convert: three instances.
  j["nodes"][0]["extensions"] = {
      {"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", 0}, {"SCALE", 1}}}}}};
  Scene scene = read(j);
  EXPECT_EQ(convert(scene, ConvertOptions{}), "");
  EXPECT_TRUE(output_ok_);
}

}  // namespace
}  // namespace curvify::reliability
