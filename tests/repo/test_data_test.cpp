// The curated third-party test data (tests/data, README.md there) keeps its rules: every
// model has its licence file and a line in the data README, only accepted licences, at most
// 15 MB in all, no file that no model uses, and the real-world features the tests rely on
// stay covered (variants, Draco, quantization, sparse accessors, skins, morph targets,
// instancing, cameras, lights, textures, several primitives a mesh, OBJ with MTL).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "gltf_test_support.h"
#include "test_data.h"

namespace curvify::test {
namespace {

namespace fs = std::filesystem;
using gltf_test::json_of;
using nlohmann::json;

const fs::path kData = test_data::curated();
const fs::path kModels = kData / "glTF-Sample-Assets" / "Models";

std::string text_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<fs::path> sorted(fs::directory_iterator it) {
  std::vector<fs::path> v;
  for (const auto& e : it) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<fs::path> model_folders() {
  return sorted(fs::directory_iterator(kModels));
}

// Every .gltf/.glb of the curated set.
std::vector<fs::path> gltf_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(kModels)) {
    const std::string ext = lower(e.path().extension().string());
    if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A URI as a file name: percent escapes decoded.
std::string decode_uri(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size()) {
      out.push_back(char(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

// The licences the project accepts for test data, with the reason (README.md, "Licences").
const std::set<std::string> kAccepted = {"CC0-1.0", "CC-BY-4.0", "LicenseRef-CC-BY-TM"};

TEST(TestData, EveryModelHasItsLicenceAndAReadmeLine) {
  const std::string readme = text_of(kData / "README.md");
  ASSERT_FALSE(readme.empty()) << kData / "README.md";
  ASSERT_FALSE(model_folders().empty()) << kModels;
  for (const fs::path& model : model_folders()) {
    const std::string name = model.filename().string();
    SCOPED_TRACE(name);
    EXPECT_TRUE(fs::is_regular_file(model / "LICENSE.md"));
    ASSERT_TRUE(fs::is_regular_file(model / "metadata.json"));
    const json metadata = json::parse(text_of(model / "metadata.json"));
    ASSERT_TRUE(metadata.contains("legal"));
    for (const json& legal : metadata["legal"]) {
      const std::string spdx = legal.value("spdx", "");
      EXPECT_TRUE(kAccepted.count(spdx)) << "licence " << spdx << " is not accepted for test data";
      EXPECT_TRUE(fs::is_regular_file(kData / "LICENSES" / (spdx + ".txt"))) << spdx;
    }
    EXPECT_NE(readme.find("`" + name + "`"), std::string::npos)
        << "no line in tests/data/README.md";
  }
  // The OBJ sources: a licence file (or the author's statement) each, and a README line.
  for (const char* source : {"obj/tinyobjloader/LICENSE", "obj/assimp/LICENSE",
                             "obj/common-3d-test-models/data/spot/README.txt"}) {
    EXPECT_TRUE(fs::is_regular_file(kData / source)) << source;
  }
  for (const std::string obj : {"tinyobjloader", "assimp", "common-3d-test-models"}) {
    EXPECT_NE(readme.find("`obj/" + obj + "/"), std::string::npos) << obj;
  }
}

TEST(TestData, AtMost15MegabytesInAll) {
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(kData))
    if (e.is_regular_file()) bytes += e.file_size();
  EXPECT_LE(bytes, 15'000'000u);
  std::cout << "[ test data ] " << bytes << " bytes\n";
}

// Only what a test uses: every file of a model's variant folder is a .gltf/.glb or a file one
// of them names; every file of the OBJ folders is an .obj, an .mtl an .obj names, or a file an
// .mtl names. (Licence and metadata files sit beside the variant folders.)
TEST(TestData, EveryFileIsUsed) {
  std::set<fs::path> used;
  for (const fs::path& file : gltf_files()) {
    used.insert(file);
    const json j = json_of(file);
    for (const char* kind : {"buffers", "images"})
      for (const json& item : j.value(kind, json::array())) {
        const std::string uri = item.value("uri", "");
        if (!uri.empty() && uri.rfind("data:", 0) != 0)
          used.insert((file.parent_path() / decode_uri(uri)).lexically_normal());
      }
  }
  for (const auto& e : fs::recursive_directory_iterator(kData / "obj")) {
    if (!e.is_regular_file() || lower(e.path().extension().string()) != ".obj") continue;
    used.insert(e.path());
    std::istringstream lines(text_of(e.path()));
    for (std::string line; std::getline(lines, line);) {
      std::istringstream tokens(line);
      std::string keyword;
      tokens >> keyword;
      if (keyword != "mtllib") continue;
      for (std::string mtl; tokens >> mtl;) {
        const fs::path mtl_file = (e.path().parent_path() / mtl).lexically_normal();
        used.insert(mtl_file);
        std::istringstream mtl_lines(text_of(mtl_file));
        for (std::string m; std::getline(mtl_lines, m);) {
          std::istringstream t(m);
          std::string k, last;
          t >> k;
          if (k.rfind("map_", 0) != 0 && k != "bump" && k != "disp") continue;
          for (std::string w; t >> w;) last = w;
          std::replace(last.begin(), last.end(), '\\', '/');
          used.insert((mtl_file.parent_path() / last).lexically_normal());
        }
      }
    }
  }
  for (const auto& e : fs::recursive_directory_iterator(kData)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = e.path().lexically_relative(kData);
    const std::string name = e.path().filename().string();
    const bool meta = rel.begin()->string() == "LICENSES" || name == "README.md" ||
                      name == "README.txt" || name == "LICENSE" || name == "LICENSE.md" ||
                      name == "metadata.json";
    if (!meta) {
      EXPECT_TRUE(used.count(e.path().lexically_normal())) << rel << " is used by no model";
    }
  }
}

// The features the asset tests (round trips, conversion invariants, the conformance sweep)
// must keep meeting in real-world files.
TEST(TestData, CoversTheRealWorldFeatures) {
  std::map<std::string, std::vector<std::string>> seen;
  auto note = [&](const std::string& feature, const fs::path& file) {
    seen[feature].push_back(file.lexically_relative(kModels).string());
  };
  for (const fs::path& file : gltf_files()) {
    const json j = json_of(file);
    if (lower(file.extension().string()) == ".glb") note("glb", file);
    bool embedded = false, external = false;
    for (const json& b : j.value("buffers", json::array())) {
      const std::string uri = b.value("uri", "");
      (uri.rfind("data:", 0) == 0 ? embedded : external) |= !uri.empty();
    }
    if (embedded) note("embedded .gltf", file);
    if (external) note(".gltf with a separate .bin", file);
    for (const json& e : j.value("extensionsUsed", json::array())) note(e.get<std::string>(), file);
    for (const json& a : j.value("accessors", json::array()))
      if (a.contains("sparse")) {
        note("sparse accessor", file);
        break;
      }
    if (!j.value("skins", json::array()).empty()) note("skin", file);
    if (!j.value("cameras", json::array()).empty()) note("camera", file);
    if (!j.value("images", json::array()).empty()) note("texture", file);
    if (!j.value("animations", json::array()).empty()) note("animation", file);
    for (const json& mesh : j.value("meshes", json::array())) {
      const json prims = mesh.value("primitives", json::array());
      if (prims.size() > 1) note("several primitives a mesh", file);
      for (const json& p : prims) {
        if (p.contains("targets")) note("morph targets", file);
        if (p.value("mode", 4) != 4) note("points or lines", file);
      }
    }
  }
  bool obj_with_mtl = false;
  for (const auto& e : fs::recursive_directory_iterator(kData / "obj"))
    if (lower(e.path().extension().string()) == ".mtl") obj_with_mtl = true;
  EXPECT_TRUE(obj_with_mtl) << "no OBJ with an MTL";
  for (const char* feature :
       {"glb", "embedded .gltf", ".gltf with a separate .bin", "KHR_draco_mesh_compression",
        "KHR_mesh_quantization", "sparse accessor", "skin", "morph targets",
        "EXT_mesh_gpu_instancing", "camera", "KHR_lights_punctual", "texture", "animation",
        "KHR_texture_transform", "several primitives a mesh", "points or lines"}) {
    EXPECT_FALSE(seen[feature].empty()) << "no curated model has: " << feature;
  }
}

}  // namespace
}  // namespace curvify::test
