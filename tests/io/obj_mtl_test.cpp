// OBJ + MTL reader, the MTL side: materials, their textures and texture options, and the files
// they may refer to. Small fixtures written by the tests, ground truth worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "obj_test_support.h"

namespace curvify::test {
namespace {

TEST(ObjReader, MissingMtlIsAWarningAndTheMaterialStillExists) {
  TempFolder folder;
  const auto file = folder.write("lost.obj",
                                 "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                 "usemtl red\nf 1 2 3\n");
  const Loaded loaded = load(file);
  EXPECT_TRUE(
      any_warning_contains(loaded, "lost.obj: line 1: material library 'nowhere.mtl' not found"))
      << all_warnings(loaded);
  EXPECT_TRUE(any_warning_contains(loaded, "material 'red' not found")) << all_warnings(loaded);
  ASSERT_EQ(loaded.scene.document.materials.size(), 1u);
  EXPECT_EQ(loaded.scene.document.materials[0].name, "red");
  EXPECT_EQ(only_primitive(loaded.scene).material, 0);
}

TEST(ObjReader, MissingTextureIsAWarningAndTheMaterialKeepsItsColour) {
  TempFolder folder;
  folder.write("m.mtl", "newmtl wood\nKd 0.5 0.25 0.125\nmap_Kd planks.png\n");
  const auto file = folder.write("t.obj",
                                 "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n"
                                 "usemtl wood\nf 1/1 2/1 3/1\n");
  const Loaded loaded = load(file);
  EXPECT_TRUE(any_warning_contains(
      loaded, "m.mtl: line 3: texture 'planks.png' of material 'wood' not found"))
      << all_warnings(loaded);
  const auto& material = loaded.scene.document.materials.at(0);
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.index, -1);
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorFactor,
            (std::vector<double>{0.5, 0.25, 0.125, 1.0}));
  EXPECT_TRUE(loaded.scene.document.images.empty());
}

TEST(ObjReader, MtlValuesMapToMetallicRoughness) {
  TempFolder folder;
  const std::string png = fake_png("base");
  folder.write("textures/base.png", png);
  folder.write("textures/normal.png", fake_png("normal"));
  folder.write("glow.jpg", std::string("\xff\xd8\xff\xe0 jpeg", 9));
  folder.write("lib.mtl",
               "# materials\n"
               "newmtl glass\n"
               "Ka 0.1 0.1 0.1\nKd 0.2 0.4 0.6\nKs 0.5 0.5 0.5\nNs 98\nd 0.5\nillum 4\n"
               "map_Kd -s 2 3 1 -o 0.25 0.5 0 textures\\base.png\n"
               "map_Bump -bm 0.7 textures/normal.png\n"
               "Ke 2 1 0\nmap_Ke -clamp on glow.jpg\n"
               "Ni 1.45\nsharpness 60\nmy_renderer_flag yes please\n"
               "newmtl tinted\nKd 1 1 1\nTr 0.25\nPr 0.3\nPm 0.9\n"
               "newmtl plain\nKd 0.8\n");
  const auto file = folder.write("lit.obj",
                                 "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                 "usemtl glass\nf 1 2 3\nusemtl tinted\nf 1 2 3\n"
                                 "usemtl plain\nf 1 2 3\n");
  const Loaded loaded = load(file);
  const auto& document = loaded.scene.document;
  check_scene(loaded.scene, "lit.obj");
  ASSERT_EQ(document.materials.size(), 3u);

  const tinygltf::Material& glass = document.materials[0];
  const auto& pbr = glass.pbrMetallicRoughness;
  EXPECT_EQ(pbr.baseColorFactor, (std::vector<double>{0.2, 0.4, 0.6, 0.5}));
  EXPECT_EQ(glass.alphaMode, "BLEND");
  EXPECT_DOUBLE_EQ(pbr.roughnessFactor, std::sqrt(2.0 / 100.0));  // Ns 98
  EXPECT_EQ(pbr.metallicFactor, 0.0);
  // Ke 2 1 0: factor (1, 0.5, 0) with strength 2.
  EXPECT_EQ(glass.emissiveFactor, (std::vector<double>{1, 0.5, 0}));
  ASSERT_EQ(glass.extensions.count("KHR_materials_emissive_strength"), 1u);
  EXPECT_EQ(glass.extensions.at("KHR_materials_emissive_strength")
                .Get("emissiveStrength")
                .GetNumberAsDouble(),
            2.0);

  // Base colour texture: image bytes kept, uri as written (with '/'), KHR_texture_transform.
  ASSERT_GE(pbr.baseColorTexture.index, 0);
  const tinygltf::Texture& base = document.textures.at(std::size_t(pbr.baseColorTexture.index));
  const tinygltf::Image& base_image = document.images.at(std::size_t(base.source));
  EXPECT_EQ(base_image.uri, "textures/base.png");
  EXPECT_EQ(base_image.mimeType, "image/png");
  EXPECT_EQ(std::string(base_image.image.begin(), base_image.image.end()), png);
  EXPECT_EQ(base.sampler, -1);
  const tinygltf::Value& transform = pbr.baseColorTexture.extensions.at("KHR_texture_transform");
  // -s 2 3, -o 0.25 0.5 with v flipped: offset (0.25, 1 - 3 - 0.5), scale (2, 3).
  EXPECT_EQ(transform.Get("scale").Get(0).GetNumberAsDouble(), 2.0);
  EXPECT_EQ(transform.Get("scale").Get(1).GetNumberAsDouble(), 3.0);
  EXPECT_EQ(transform.Get("offset").Get(0).GetNumberAsDouble(), 0.25);
  EXPECT_EQ(transform.Get("offset").Get(1).GetNumberAsDouble(), -2.5);
  EXPECT_NE(std::find(document.extensionsUsed.begin(), document.extensionsUsed.end(),
                      "KHR_texture_transform"),
            document.extensionsUsed.end());

  // Normal map with its -bm scale.
  ASSERT_GE(glass.normalTexture.index, 0);
  EXPECT_DOUBLE_EQ(glass.normalTexture.scale, 0.7);
  // Emissive texture with a clamping sampler.
  ASSERT_GE(glass.emissiveTexture.index, 0);
  const tinygltf::Texture& glow = document.textures.at(std::size_t(glass.emissiveTexture.index));
  EXPECT_EQ(document.images.at(std::size_t(glow.source)).mimeType, "image/jpeg");
  ASSERT_GE(glow.sampler, 0);
  EXPECT_EQ(document.samplers.at(std::size_t(glow.sampler)).wrapS,
            TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE);
  EXPECT_EQ(document.images.size(), 3u);

  // What glTF cannot say is kept in extras["mtl"].
  const tinygltf::Value& extras = glass.extras.Get("mtl");
  ASSERT_TRUE(extras.IsObject());
  EXPECT_EQ(extras.Get("illum").GetNumberAsDouble(), 4.0);
  EXPECT_EQ(extras.Get("Ns").GetNumberAsDouble(), 98.0);
  EXPECT_EQ(extras.Get("Ni").GetNumberAsDouble(), 1.45);
  EXPECT_EQ(extras.Get("Ks").Get(1).GetNumberAsDouble(), 0.5);
  EXPECT_EQ(extras.Get("my_renderer_flag").Get<std::string>(), "yes please");

  const tinygltf::Material& tinted = document.materials[1];
  EXPECT_EQ(tinted.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{1, 1, 1, 0.75}));
  EXPECT_EQ(tinted.alphaMode, "BLEND");
  EXPECT_DOUBLE_EQ(tinted.pbrMetallicRoughness.roughnessFactor, 0.3);
  EXPECT_DOUBLE_EQ(tinted.pbrMetallicRoughness.metallicFactor, 0.9);

  const tinygltf::Material& plain = document.materials[2];
  EXPECT_EQ(plain.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{0.8, 0.8, 0.8, 1}));
  EXPECT_EQ(plain.alphaMode, "OPAQUE");
  EXPECT_EQ(plain.pbrMetallicRoughness.roughnessFactor, 1.0);
  EXPECT_EQ(plain.emissiveFactor, (std::vector<double>{0, 0, 0}));
}

TEST(ObjReader, TextureOptionsWithoutGltfEquivalentAreWarned) {
  TempFolder folder;
  folder.write("a.png", fake_png("a"));
  folder.write("m.mtl", "newmtl m\nmap_Kd -mm 0 1 -blendu off a.png\nmap_Ks a.png\n");
  const auto file =
      folder.write("o.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  const Loaded loaded = load(file);
  EXPECT_TRUE(any_warning_contains(loaded, "texture option -mm of 'map_Kd' not supported"))
      << all_warnings(loaded);
  EXPECT_TRUE(any_warning_contains(loaded, "texture option -blendu")) << all_warnings(loaded);
  EXPECT_TRUE(any_warning_contains(loaded, "'map_Ks' has no glTF equivalent"))
      << all_warnings(loaded);
  const auto& material = loaded.scene.document.materials.at(0);
  EXPECT_GE(material.pbrMetallicRoughness.baseColorTexture.index, 0);  // a.png, options skipped
  EXPECT_EQ(material.extras.Get("mtl").Get("map_Ks").Get<std::string>(), "a.png");
}

TEST(ObjReader, ReferencesOutsideTheObjFolderAreRefusedUnlessAllowed) {
  TempFolder folder;
  folder.write("outside.png", fake_png("outside"));
  folder.write("shared.mtl", "newmtl m\nKd 1 1 1\n");
  folder.write("model/m.mtl", "newmtl n\nmap_Kd ../outside.png\n");
  const auto file = folder.write("model/o.obj",
                                 "mtllib ../shared.mtl m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                 "usemtl n\nf 1 2 3\n");
  const Loaded refused = load(file);
  EXPECT_TRUE(
      any_warning_contains(refused, "material library '../shared.mtl' is outside the OBJ's folder"))
      << all_warnings(refused);
  EXPECT_TRUE(any_warning_contains(
      refused, "texture '../outside.png' of material 'n' is outside the OBJ's folder"))
      << all_warnings(refused);
  EXPECT_TRUE(refused.scene.document.images.empty());
  ASSERT_EQ(refused.scene.document.materials.size(), 1u);  // only n, from m.mtl

  ReadOptions allow;
  allow.allow_external_uris = true;
  const Loaded allowed = load(file, allow);
  EXPECT_EQ(allowed.scene.document.materials.size(), 2u);
  ASSERT_EQ(allowed.scene.document.images.size(), 1u);
  EXPECT_EQ(allowed.scene.document.images[0].uri, "../outside.png");

  folder.write("abs.mtl", "newmtl a\nmap_Kd " + (folder.path() / "outside.png").string() + "\n");
  const Loaded absolute = load(folder.write("abs.obj", "mtllib abs.mtl\n"));
  EXPECT_TRUE(any_warning_contains(absolute, "is an absolute path; skipped"))
      << all_warnings(absolute);
}
}  // namespace
}  // namespace curvify::test
