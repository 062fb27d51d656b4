// EXT_meshopt_compression buffer views that lie: each gives one line naming the file and the
// bufferView, and the decoded size a view declares is checked against the memory budget
// before anything is decoded. The files are fuzz/meshopt_fuzzer.cpp's layout around data that
// libmeshoptimizer's own encoders made, then broken one property at a time.
#include <meshoptimizer.h>

#include "fuzz_support.h"
#include "reliability_support.h"

namespace curvify::reliability {
namespace {

// A triangle: float positions (layout 0), 16-bit TRIANGLES indices.
fuzz::MeshoptInput triangle_input() {
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const unsigned indices[] = {0, 1, 2};
  fuzz::MeshoptInput in;
  in.selector = 0;
  in.vertices = 3;
  in.triangles = 1;
  in.vertex_data.resize(meshopt_encodeVertexBufferBound(3, 12));
  in.vertex_data.resize(
      meshopt_encodeVertexBuffer(in.vertex_data.data(), in.vertex_data.size(), positions, 3, 12));
  in.index_data.resize(meshopt_encodeIndexBufferBound(3, 3));
  in.index_data.resize(
      meshopt_encodeIndexBuffer(in.index_data.data(), in.index_data.size(), indices, 3));
  return in;
}

// The .glb with its JSON edited by `edit`.
template <typename F>
std::vector<std::uint8_t> edited(const std::vector<std::uint8_t>& glb, F&& edit) {
  std::uint32_t json_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  json doc = json::parse(glb.begin() + 20, glb.begin() + 20 + json_length);
  edit(doc);
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<std::uint8_t> out(glb.begin(), glb.begin() + 12);
  append<std::uint32_t>(out, {std::uint32_t(text.size()), 0x4E4F534A});
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), glb.begin() + 20 + json_length, glb.end());
  const auto total = std::uint32_t(out.size());
  std::memcpy(out.data() + 8, &total, 4);
  return out;
}

json& vertex_ext(json& doc) {
  return doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"];
}

class HostileMeshopt : public ::testing::Test {
 protected:
  std::string error_of(const std::vector<std::uint8_t>& glb, const ReadOptions& options = {}) {
    const fs::path file = dir_ / "meshopt.glb";
    write_bytes(file, glb);
    const std::string e = read_error(file, options);
    EXPECT_ONE_LINE_ERROR(e, file);
    return e;
  }
  TempDir dir_;
};

TEST_F(HostileMeshopt, TheUnbrokenFileReads) {
  const fs::path file = dir_ / "meshopt.glb";
  write_bytes(file, fuzz::meshopt_glb(triangle_input()));
  const Scene s = read_scene(file);
  ASSERT_EQ(s.data.size(), 2u);
  EXPECT_EQ(s.data[0].count, 3u);
  EXPECT_EQ(s.data[1].to_indices(), (std::vector<std::uint32_t>{0, 1, 2}));
  float x1;
  std::memcpy(&x1, s.data[0].bytes.data() + 12, 4);
  EXPECT_EQ(x1, 1.0f);
  EXPECT_TRUE(s.document.extensionsRequired.empty() ||
              std::find(s.document.extensionsRequired.begin(), s.document.extensionsRequired.end(),
                        "EXT_meshopt_compression") == s.document.extensionsRequired.end());
}

TEST_F(HostileMeshopt, DecodedSizesOverTheBudgetAreRefusedBeforeDecoding) {
  // 65535 equal vertices compress to about 12 KB and decode to 786 KB, held twice while
  // reading (the decoded view, then the accessor's data): 1.6 MB fit in a budget of 2 MB. Two
  // more views over the same bytes ask for 1.6 MB more: the second of them is refused before
  // it is decoded.
  fuzz::MeshoptInput in = triangle_input();
  in.vertices = 65535;
  const std::vector<float> zeros(3 * in.vertices, 0.0f);
  in.vertex_data.resize(meshopt_encodeVertexBufferBound(in.vertices, 12));
  in.vertex_data.resize(meshopt_encodeVertexBuffer(in.vertex_data.data(), in.vertex_data.size(),
                                                   zeros.data(), in.vertices, 12));
  ASSERT_LT(in.vertex_data.size(), 20000u);
  const auto glb = fuzz::meshopt_glb(in);
  ReadOptions budget;
  budget.max_bytes = 2000000;
  const fs::path file = dir_ / "one.glb";
  write_bytes(file, glb);
  EXPECT_EQ(read_scene(file, budget).data[0].count, 65535u);  // one copy fits
  const std::string e = error_of(edited(glb,
                                        [](json& d) {
                                          d["bufferViews"].push_back(d["bufferViews"][0]);
                                          d["bufferViews"].push_back(d["bufferViews"][0]);
                                        }),
                                 budget);
  EXPECT_CONTAINS(e,
                  "bufferViews[3].EXT_meshopt_compression: decoded data would exceed the "
                  "limit of 2000000 bytes");
}

TEST_F(HostileMeshopt, DataThatDoesNotDecode) {
  fuzz::MeshoptInput in = triangle_input();
  in.vertex_data.resize(in.vertex_data.size() / 2);
  EXPECT_CONTAINS(error_of(fuzz::meshopt_glb(in)),
                  "bufferViews[0].EXT_meshopt_compression: the "
                  "compressed data does not decode");
  in = triangle_input();
  in.index_data.resize(2);
  EXPECT_CONTAINS(error_of(fuzz::meshopt_glb(in)), "bufferViews[1].EXT_meshopt_compression");
}

TEST_F(HostileMeshopt, AVertexCodecThisLibraryDoesNotKnow) {
  fuzz::MeshoptInput in = triangle_input();
  in.vertex_data[0] = 0xa1;  // version 1 (KHR_meshopt_compression allows it)
  EXPECT_CONTAINS(error_of(fuzz::meshopt_glb(in)), "vertex codec version 1 is not supported");
}

TEST_F(HostileMeshopt, PropertiesThatLie) {
  const auto glb = fuzz::meshopt_glb(triangle_input());
  struct Case {
    std::function<void(json&)> edit;
    const char* message;
  };
  const std::vector<Case> cases = {
      {[](json& d) { vertex_ext(d)["mode"] = "POINTS"; },
       "is not ATTRIBUTES, TRIANGLES or INDICES"},
      {[](json& d) { vertex_ext(d)["filter"] = "COLOR"; }, "'COLOR' is not supported"},
      {[](json& d) { vertex_ext(d)["filter"] = "QUATERNION"; }, "is not 8 (filter QUATERNION)"},
      {[](json& d) { vertex_ext(d)["byteStride"] = 6; }, "is not a multiple of 4 in 4..256"},
      {[](json& d) { vertex_ext(d)["byteLength"] = 1u << 20; }, "reads past buffers[0]"},
      {[](json& d) { vertex_ext(d)["buffer"] = 1; }, "a fallback buffer"},
      {[](json& d) { vertex_ext(d)["buffer"] = 7; }, "there are 2 buffers"},
      {[](json& d) { vertex_ext(d)["count"] = 4; }, "is not the bufferView's byteLength 36"},
      {[](json& d) { vertex_ext(d)["count"] = -4; }, "is not a non-negative integer"},
      {[](json& d) { vertex_ext(d).erase("byteStride"); }, "'byteStride' is missing"},
      {[](json& d) { vertex_ext(d) = 3; }, "is not a JSON object"},
      {[](json& d) { d["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["count"] = 4; },
       "is not a multiple of 3 (mode TRIANGLES)"},
      {[](json& d) {
         d["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["filter"] = "EXPONENTIAL";
       },
       "needs mode ATTRIBUTES"},
      {[](json& d) { d["bufferViews"][1].erase("extensions"); }, "a meshopt fallback buffer"},
      {[](json& d) {
         d["bufferViews"][0]["extensions"]["KHR_meshopt_compression"] = vertex_ext(d);
       },
       "both EXT_meshopt_compression and KHR_meshopt_compression"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    const std::string e = error_of(edited(glb, c.edit));
    EXPECT_CONTAINS(e, c.message);
    EXPECT_CONTAINS(e, "bufferViews[");
  }
}

TEST_F(HostileMeshopt, KhrMeshoptCompressionWithTheVersion0CodecReads) {
  const auto glb = edited(fuzz::meshopt_glb(triangle_input()), [](json& d) {
    for (auto& v : d["bufferViews"]) {
      v["extensions"]["KHR_meshopt_compression"] = v["extensions"]["EXT_meshopt_compression"];
      v["extensions"].erase("EXT_meshopt_compression");
    }
    d["buffers"][1]["extensions"] = {{"KHR_meshopt_compression", {{"fallback", true}}}};
    d["extensionsUsed"] =
        d["extensionsRequired"] = {"KHR_meshopt_compression", "KHR_mesh_quantization"};
  });
  const fs::path file = dir_ / "khr.glb";
  write_bytes(file, glb);
  const Scene s = read_scene(file);
  EXPECT_EQ(s.data[1].to_indices(), (std::vector<std::uint32_t>{0, 1, 2}));
}

}  // namespace
}  // namespace curvify::reliability
