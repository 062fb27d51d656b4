// Round trip over every .gltf/.glb of the Khronos sample models (tests/data, or
// $CURVIFY_ASSETS: test_data.h): read, write .glb and
// .gltf, read again; the two scenes must be equal (counts, names, extras, extensions,
// attribute data bit for bit, indices as triangles, materials, textures, image bytes), the
// output byte-identical when written twice, and extras/extensions verbatim in the JSON.
#include <map>
#include <set>

#include "gltf_test_support.h"

namespace curvify::gltf_test {
namespace {

bool used_as_indices(const tinygltf::Model& m, std::size_t accessor) {
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives)
      if (p.indices == int(accessor)) return true;
  return false;
}

template <typename T>
std::set<std::string> as_set(const std::vector<T>& v) {
  return {v.begin(), v.end()};
}

void expect_same_scene(const Scene& a, const Scene& b) {
  const auto& x = a.document;
  const auto& y = b.document;
  ASSERT_EQ(x.accessors.size(), y.accessors.size());
  EXPECT_EQ(x.animations.size(), y.animations.size());
  EXPECT_EQ(x.materials.size(), y.materials.size());
  ASSERT_EQ(x.meshes.size(), y.meshes.size());
  ASSERT_EQ(x.nodes.size(), y.nodes.size());
  EXPECT_EQ(x.textures.size(), y.textures.size());
  ASSERT_EQ(x.images.size(), y.images.size());
  EXPECT_EQ(x.skins.size(), y.skins.size());
  EXPECT_EQ(x.samplers.size(), y.samplers.size());
  EXPECT_EQ(x.cameras.size(), y.cameras.size());
  EXPECT_EQ(x.scenes.size(), y.scenes.size());
  EXPECT_EQ(x.lights.size(), y.lights.size());
  EXPECT_EQ(x.defaultScene, y.defaultScene);
  EXPECT_EQ(as_set(x.extensionsUsed), as_set(y.extensionsUsed));
  EXPECT_EQ(as_set(x.extensionsRequired), as_set(y.extensionsRequired));
  EXPECT_TRUE(x.asset == y.asset);
  EXPECT_TRUE(x.extras == y.extras);
  EXPECT_TRUE(x.extensions == y.extensions);

  for (std::size_t i = 0; i < x.accessors.size(); ++i) {
    SCOPED_TRACE("accessors[" + std::to_string(i) + "]");
    const auto& p = x.accessors[i];
    const auto& q = y.accessors[i];
    EXPECT_EQ(p.name, q.name);
    EXPECT_TRUE(p.extras == q.extras);
    EXPECT_TRUE(p.extensions == q.extensions);
    const AccessorData& d = a.data[i];
    const AccessorData& e = b.data[i];
    ASSERT_EQ(d.count, e.count);
    ASSERT_EQ(d.type, e.type);
    if (used_as_indices(x, i)) {
      EXPECT_EQ(d.to_indices(), e.to_indices());  // the index type may shrink
    } else {
      EXPECT_EQ(d.component_type, e.component_type);
      EXPECT_EQ(d.normalized, e.normalized);
      EXPECT_TRUE(d.bytes == e.bytes) << "data differs";
    }
  }
  for (std::size_t i = 0; i < x.meshes.size(); ++i) {
    SCOPED_TRACE("meshes[" + std::to_string(i) + "]");
    EXPECT_EQ(x.meshes[i].name, y.meshes[i].name);
    EXPECT_TRUE(x.meshes[i].extras == y.meshes[i].extras);
    EXPECT_EQ(x.meshes[i].weights, y.meshes[i].weights);
    ASSERT_EQ(x.meshes[i].primitives.size(), y.meshes[i].primitives.size());
    for (std::size_t j = 0; j < x.meshes[i].primitives.size(); ++j) {
      const auto& p = x.meshes[i].primitives[j];
      const auto& q = y.meshes[i].primitives[j];
      EXPECT_EQ(p.attributes, q.attributes);
      EXPECT_EQ(p.indices, q.indices);
      EXPECT_EQ(p.mode, q.mode);
      EXPECT_EQ(p.material, q.material);
      EXPECT_EQ(p.targets, q.targets);
      EXPECT_TRUE(p.extras == q.extras);
      EXPECT_TRUE(p.extensions == q.extensions);
    }
  }
  for (std::size_t i = 0; i < x.nodes.size(); ++i) {
    SCOPED_TRACE("nodes[" + std::to_string(i) + "]");
    const auto& p = x.nodes[i];
    const auto& q = y.nodes[i];
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.children, q.children);
    EXPECT_EQ(p.mesh, q.mesh);
    EXPECT_EQ(p.skin, q.skin);
    EXPECT_EQ(p.camera, q.camera);
    EXPECT_EQ(p.translation, q.translation);
    EXPECT_EQ(p.rotation, q.rotation);
    EXPECT_EQ(p.scale, q.scale);
    EXPECT_EQ(p.matrix, q.matrix);
    EXPECT_EQ(p.weights, q.weights);
    EXPECT_TRUE(p.extras == q.extras);
    EXPECT_TRUE(p.extensions == q.extensions);
  }
  for (std::size_t i = 0; i < x.materials.size() && i < y.materials.size(); ++i) {
    // values/additionalValues are tinygltf's legacy copies of what was literally written
    // (an explicit default texCoord 0, say); the material itself is compared.
    auto p = x.materials[i], q = y.materials[i];
    p.values.clear(), p.additionalValues.clear(), q.values.clear(), q.additionalValues.clear();
    EXPECT_TRUE(p == q) << "materials[" << i << "] '" << p.name << "'";
  }
  for (std::size_t i = 0; i < x.textures.size() && i < y.textures.size(); ++i)
    EXPECT_TRUE(x.textures[i] == y.textures[i]) << "textures[" << i << "]";
  for (std::size_t i = 0; i < x.samplers.size() && i < y.samplers.size(); ++i)
    EXPECT_TRUE(x.samplers[i] == y.samplers[i]) << "samplers[" << i << "]";
  for (std::size_t i = 0; i < x.cameras.size() && i < y.cameras.size(); ++i)
    EXPECT_TRUE(x.cameras[i] == y.cameras[i]) << "cameras[" << i << "]";
  for (std::size_t i = 0; i < x.lights.size() && i < y.lights.size(); ++i)
    EXPECT_TRUE(x.lights[i] == y.lights[i]) << "lights[" << i << "]";
  for (std::size_t i = 0; i < x.skins.size() && i < y.skins.size(); ++i)
    EXPECT_TRUE(x.skins[i] == y.skins[i]) << "skins[" << i << "]";
  for (std::size_t i = 0; i < x.animations.size() && i < y.animations.size(); ++i)
    EXPECT_TRUE(x.animations[i] == y.animations[i]) << "animations[" << i << "]";
  for (std::size_t i = 0; i < x.scenes.size() && i < y.scenes.size(); ++i)
    EXPECT_TRUE(x.scenes[i] == y.scenes[i]) << "scenes[" << i << "]";
  for (std::size_t i = 0; i < x.images.size(); ++i) {
    SCOPED_TRACE("images[" + std::to_string(i) + "]");
    EXPECT_EQ(x.images[i].name, y.images[i].name);
    EXPECT_EQ(x.images[i].mimeType, y.images[i].mimeType);
    EXPECT_TRUE(x.images[i].image == y.images[i].image) << "image bytes differ";
    EXPECT_TRUE(x.images[i].extras == y.images[i].extras);
  }
}

// Every "extras" and "extensions" object by its JSON path, outside buffers and buffer
// views, without the extensions the reader decodes.
void collect(const json& j, const std::string& path, std::map<std::string, json>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = path + "/" + it.key();
      if (path.empty() && (it.key() == "buffers" || it.key() == "bufferViews")) continue;
      if (it.key() == "extras") {
        out[p] = it.value();
      } else if (it.key() == "extensions" && it.value().is_object()) {
        json e = it.value();
        e.erase("KHR_draco_mesh_compression");
        if (!e.empty()) out[p] = e;
      } else {
        collect(it.value(), p, out);
      }
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) collect(j[i], path + "/" + std::to_string(i), out);
  }
}

std::string test_name(const fs::path& file) {
  std::string name = fs::relative(file, sample_assets()).string();
  std::string out;
  for (char c : name) out.push_back(std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
  return out;
}

class SampleRoundTrip : public ::testing::TestWithParam<fs::path> {};

TEST(SampleAssets, ArePresent) {
  EXPECT_FALSE(sample_files().empty()) << "no .gltf or .glb under " << sample_assets();
}

TEST_P(SampleRoundTrip, ReadWriteReadIsLosslessAndDeterministic) {
  const fs::path source = GetParam();
  std::vector<std::string> warnings;
  ReadOptions options;
  options.warn = [&](const std::string& w) { warnings.push_back(w); };
  const Scene original = read_scene(source, options);
  check_scene(original, source.string());
  for (const auto& w : warnings) EXPECT_EQ(w.find('\n'), std::string::npos) << w;

  TempDir dir;
  for (const std::string ext : {".glb", ".gltf"}) {
    SCOPED_TRACE(ext);
    fs::create_directories(dir / "first");
    fs::create_directories(dir / "second");
    fs::create_directories(dir / "third");
    const fs::path first = dir / "first" / ("out" + ext);
    write_scene(original, first);
    const Scene reread = read_scene(first);
    expect_same_scene(original, reread);

    // The same scene written twice, and the re-read scene written again, are identical.
    write_scene(original, dir / "second" / ("out" + ext));
    write_scene(reread, dir / "third" / ("out" + ext));
    for (const auto& e : fs::directory_iterator(dir / "first")) {
      const auto name = e.path().filename();
      EXPECT_TRUE(read_bytes(e.path()) == read_bytes(dir / "second" / name))
          << name << " differs between writes";
      EXPECT_TRUE(read_bytes(e.path()) == read_bytes(dir / "third" / name))
          << name << " differs after a re-read";
    }

    // Extras and extensions come out as they were written in the source.
    std::map<std::string, json> before, after;
    collect(json_of(source), "", before);
    collect(json_of(first), "", after);
    EXPECT_TRUE(before == after) << json(before).dump() << "\nbecame\n" << json(after).dump();
    for (const auto& sub : {"first", "second", "third"}) fs::remove_all(dir / sub);
  }
}

INSTANTIATE_TEST_SUITE_P(Khronos, SampleRoundTrip, ::testing::ValuesIn(sample_files()),
                         [](const auto& info) { return test_name(info.param); });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SampleRoundTrip);

}  // namespace
}  // namespace curvify::gltf_test
