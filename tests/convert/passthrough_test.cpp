// What the converter does not need to understand passes through a conversion: KTX2
// (KHR_texture_basisu) and WebP (EXT_texture_webp) images byte for byte, and the KHR_materials_*
// extensions (clearcoat, transmission, volume, ior, specular, sheen, iridescence,
// emissive_strength, unlit, variants) with their original JSON text, in .glb and .gltf output,
// plain and meshopt-compressed. EXT_mesh_gpu_instancing is the exception: its instances are
// placed as nodes (a Euclidean instance translation is no isometry of curved space).
// The test file is generated here (a triangle, a PNG, a KTX2 and a WebP image).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "curvify/convert.h"
#include "curvify/io.h"

namespace curvify {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void put_floats(std::vector<std::uint8_t>& out, std::initializer_list<float> values) {
  for (float f : values) {
    std::uint8_t b[4];
    std::memcpy(b, &f, 4);
    out.insert(out.end(), b, b + 4);
  }
}

// Image bytes the converter never decodes: only their first bytes are real (the formats' magic
// numbers, which the reader's MIME sniffing and a decoder look at).
std::vector<std::uint8_t> fake_image(std::initializer_list<std::uint8_t> magic, std::size_t size,
                                     std::uint8_t fill) {
  std::vector<std::uint8_t> out(magic);
  out.resize(size, fill);
  return out;
}
const std::vector<std::uint8_t> kPng =
    fake_image({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}, 40, 1);
const std::vector<std::uint8_t> kKtx2 =
    fake_image({0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'}, 80, 2);
const std::vector<std::uint8_t> kWebp =
    fake_image({'R', 'I', 'F', 'F', 22, 0, 0, 0, 'W', 'E', 'B', 'P', 'V', 'P', '8', 'L'}, 30, 3);

const json kMaterialExtensions = json::parse(R"({
  "KHR_materials_clearcoat": {"clearcoatFactor": 0.5, "clearcoatTexture": {"index": 1}},
  "KHR_materials_transmission": {"transmissionFactor": 0.25},
  "KHR_materials_volume": {"thicknessFactor": 0.1, "attenuationColor": [1, 0.5, 0.5]},
  "KHR_materials_ior": {"ior": 1.4},
  "KHR_materials_specular": {"specularFactor": 0.7, "specularColorFactor": [1, 0.9, 0.8]},
  "KHR_materials_sheen": {"sheenColorFactor": [0.1, 0.2, 0.3], "sheenRoughnessTexture": {"index": 2}},
  "KHR_materials_iridescence": {"iridescenceFactor": 1, "iridescenceIor": 1.3},
  "KHR_materials_emissive_strength": {"emissiveStrength": 4}
})");
const json kTextures = json::parse(R"([
  {"source": 0},
  {"source": 0, "extensions": {"KHR_texture_basisu": {"source": 1}}},
  {"extensions": {"EXT_texture_webp": {"source": 2}}}
])");
const json kVariants = json::parse(R"({"variants": [{"name": "red"}, {"name": "flat"}]})");
const json kMappings = json::parse(
    R"({"mappings": [{"material": 1, "variants": [1]}, {"material": 0, "variants": [0]}]})");

// The test file: its JSON and its buffer (in.bin beside it).
std::pair<json, std::vector<std::uint8_t>> passthrough_gltf() {
  std::vector<std::uint8_t> bin;
  put_floats(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});  // POSITION
  put_floats(bin, {0, 0, 1, 0, 0, 1});           // TEXCOORD_0
  json views = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                            {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 24}}});
  for (const auto* image : {&kPng, &kKtx2, &kWebp}) {
    while (bin.size() % 4) bin.push_back(0);
    views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", image->size()}});
    bin.insert(bin.end(), image->begin(), image->end());
  }
  while (bin.size() % 4) bin.push_back(0);
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed",
       {"KHR_texture_basisu", "EXT_texture_webp", "KHR_materials_clearcoat",
        "KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior",
        "KHR_materials_specular", "KHR_materials_sheen", "KHR_materials_iridescence",
        "KHR_materials_emissive_strength", "KHR_materials_unlit", "KHR_materials_variants"}},
      {"extensions", {{"KHR_materials_variants", kVariants}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}},
            {"material", 0},
            {"extensions", {{"KHR_materials_variants", kMappings}}}}}}}}},
      {"materials",
       {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
         {"extensions", kMaterialExtensions}},
        {{"extensions", {{"KHR_materials_unlit", json::object()}}}}}},
      {"textures", kTextures},
      {"images",
       {{{"bufferView", 2}, {"mimeType", "image/png"}},
        {{"bufferView", 3}, {"mimeType", "image/ktx2"}},
        {{"bufferView", 4}, {"mimeType", "image/webp"}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}}}},
      {"bufferViews", views},
      {"buffers", {{{"byteLength", bin.size()}, {"uri", "in.bin"}}}},
  };
  return {doc, bin};
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Passthrough : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("curvify-passthrough-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const auto [doc, bin] = passthrough_gltf();
    std::ofstream(dir_ / "in.gltf") << doc.dump();
    std::ofstream(dir_ / "in.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Passthrough, ExtensionsAndUndecodedImagesSurviveAConversion) {
  for (const char* name : {"out.glb", "out.gltf"})
    for (const bool meshopt : {false, true}) {
      SCOPED_TRACE(std::string(name) + (meshopt ? " meshopt" : ""));
      Scene scene = read_scene(dir_ / "in.gltf");
      ConvertOptions options;
      options.geometry = Geometry::elliptic;
      convert_scene(scene, options);
      WriteOptions write;
      write.meshopt.enabled = meshopt;
      const fs::path out = dir_ / name;
      write_scene(scene, out, write);

      // Byte-exact: the original JSON text of every extension object is in the output (the
      // writer puts back unchanged extension text verbatim; both sides are compact here for the
      // .glb, and the .gltf is compared after parsing).
      const Scene back = read_scene(out);
      const json written = json::parse(out.extension() == ".glb"
                                           ? [&] {
                                               const std::string t = text_of(out);
                                               std::uint32_t length;
                                               std::memcpy(&length, t.data() + 12, 4);
                                               return t.substr(20, length);
                                             }()
                                           : text_of(out));
      EXPECT_EQ(written["materials"][0]["extensions"], kMaterialExtensions);
      EXPECT_EQ(written["materials"][1]["extensions"],
                json::parse(R"({"KHR_materials_unlit": {}})"));
      EXPECT_EQ(written["textures"], kTextures);
      EXPECT_EQ(written["extensions"]["KHR_materials_variants"], kVariants);
      ASSERT_EQ(written["meshes"].size(), 1u);
      for (const auto& p : written["meshes"][0]["primitives"])
        EXPECT_EQ(p["extensions"]["KHR_materials_variants"], kMappings);
      for (const char* ext : {"KHR_texture_basisu", "EXT_texture_webp", "KHR_materials_clearcoat",
                              "KHR_materials_variants", "KHR_materials_unlit"})
        EXPECT_NE(
            std::find(written["extensionsUsed"].begin(), written["extensionsUsed"].end(), ext),
            written["extensionsUsed"].end())
            << ext;
      if (out.extension() == ".glb") {
        const std::string t = text_of(out);
        for (const auto& [key, value] : kMaterialExtensions.items())
          EXPECT_NE(t.find("\"" + key + "\":" + value.dump()), std::string::npos) << key;
      } else {
        // .gltf: each image a file of its own, named after its MIME type.
        EXPECT_EQ(written["images"][1]["uri"], "out_1.ktx2");
        EXPECT_EQ(written["images"][2]["uri"], "out_2.webp");
      }
      // The images byte for byte.
      ASSERT_EQ(back.document.images.size(), 3u);
      EXPECT_TRUE(back.document.images[0].image == kPng);
      EXPECT_TRUE(back.document.images[1].image == kKtx2);
      EXPECT_TRUE(back.document.images[2].image == kWebp);
      EXPECT_EQ(back.document.images[1].mimeType, "image/ktx2");
      EXPECT_EQ(back.document.images[2].mimeType, "image/webp");
    }
}

}  // namespace
}  // namespace curvify
