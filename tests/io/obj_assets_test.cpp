// Every OBJ model of the test data (tests/data/obj, or $CURVIFY_ASSETS/obj: test_data.h): it loads,
// its triangle count is the one its faces imply (corners - 2 per face, counted here independently
// of the reader), and each face's triangles have the face's area.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "obj_test_support.h"
#include "test_data.h"

namespace curvify::test {
namespace {

const fs::path assets_folder = test_data::root() / "obj";

std::vector<fs::path> obj_files() {
  std::vector<fs::path> files;
  std::error_code error;
  if (!fs::is_directory(assets_folder, error)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(assets_folder, error)) {
    std::string extension = entry.path().extension().string();
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (entry.is_regular_file() && extension == ".obj") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One face as the file gives it, with where the reader must have put it: the mesh of its
// (o, g) pair (in order of first appearance) and the triangle primitive of its material.
struct Face {
  std::vector<Vec3> corners;
  std::size_t mesh = 0;
  std::string material;
};

// A deliberately simple parser (istringstream; none of the assets continues lines).
std::vector<Face> faces_of(const fs::path& file) {
  std::vector<Face> faces;
  std::ifstream in(file);
  std::vector<Vec3> positions;
  std::string line, object, group, material;
  std::vector<std::pair<std::string, std::string>> meshes;
  while (std::getline(in, line)) {
    std::istringstream tokens(line);
    std::string keyword;
    tokens >> keyword;
    if (keyword == "v") {
      Vec3 p{};
      tokens >> p[0] >> p[1] >> p[2];
      // The reader stores floats.
      positions.push_back({double(float(p[0])), double(float(p[1])), double(float(p[2]))});
    } else if (keyword == "o") {
      std::getline(tokens >> std::ws, object);
      while (!object.empty() && std::isspace(static_cast<unsigned char>(object.back())))
        object.pop_back();
      group.clear();
    } else if (keyword == "g") {
      group.clear();
      for (std::string name; tokens >> name;) group += (group.empty() ? "" : " ") + name;
      if (group == "default") group.clear();
    } else if (keyword == "usemtl") {
      tokens >> material;
    } else if (keyword == "f") {
      Face face;
      for (std::string corner; tokens >> corner;) {
        const long index = std::stol(corner.substr(0, corner.find('/')));
        face.corners.push_back(
            positions.at(std::size_t(index > 0 ? index - 1 : long(positions.size()) + index)));
      }
      if (face.corners.size() < 3) continue;
      const auto key = std::make_pair(object, group);
      face.mesh = std::size_t(std::find(meshes.begin(), meshes.end(), key) - meshes.begin());
      if (face.mesh == meshes.size()) meshes.push_back(key);
      face.material = material;
      faces.push_back(std::move(face));
    }
  }
  return faces;
}

double size_of(const std::vector<Vec3>& corners) {
  Vec3 lo = corners[0], hi = corners[0];
  for (const Vec3& p : corners) {
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  return norm(sub(hi, lo));
}

double flatness_of(const std::vector<Vec3>& corners) {
  const Vec3 n = newell(corners);
  Vec3 c{};
  for (const Vec3& p : corners) {
    for (int k = 0; k < 3; ++k) c[k] += p[k] / double(corners.size());
  }
  double flat = 0;
  for (const Vec3& p : corners) flat = std::max(flat, std::abs(dot(sub(p, c), n)) / norm(n));
  return flat;
}

TEST(ObjAssets, EveryModelLoadsWithItsTrianglesAndArea) {
  const std::vector<fs::path> files = obj_files();
  ASSERT_FALSE(files.empty()) << "no OBJ models under " << assets_folder;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Loaded loaded;
    ASSERT_NO_THROW(loaded = load(file));
    const Scene& scene = loaded.scene;
    check_scene(scene, file.filename().string());
    const std::vector<Face> faces = faces_of(file);

    // Triangle count: corners - 2 per face.
    std::size_t expected_triangles = 0, polygons = 0, triangles = 0;
    for (const Face& face : faces) {
      expected_triangles += face.corners.size() - 2;
      polygons += face.corners.size() > 3;
    }
    for (const tinygltf::Mesh& mesh : scene.document.meshes) {
      for (const tinygltf::Primitive& primitive : mesh.primitives) {
        if (primitive.mode == TINYGLTF_MODE_TRIANGLES) {
          triangles += indices(scene, primitive).size() / 3;
        }
      }
    }
    EXPECT_EQ(triangles, expected_triangles);

    // Area, face by face: each face's triangles follow each other in its primitive. Their
    // vector area is the polygon's (any triangulation by diagonals keeps it, planar or not);
    // for planar faces their unsigned area is too (no triangle flipped or overlapping).
    struct Cursor {
      std::vector<double> positions;
      std::vector<std::uint32_t> indices;
      std::size_t next = 0;
    };
    std::map<std::pair<std::size_t, std::string>, Cursor> cursors;
    double polygon_area = 0, triangulated_area = 0;
    std::size_t planar_faces = 0, bad_faces = 0;
    for (const Face& face : faces) {
      ASSERT_LT(face.mesh, scene.document.meshes.size());
      auto [it, inserted] = cursors.try_emplace({face.mesh, face.material});
      Cursor& cursor = it->second;
      if (inserted) {
        for (const tinygltf::Primitive& primitive : scene.document.meshes[face.mesh].primitives) {
          const std::string name =
              primitive.material < 0
                  ? std::string()
                  : scene.document.materials.at(std::size_t(primitive.material)).name;
          if (primitive.mode == TINYGLTF_MODE_TRIANGLES && name == face.material) {
            cursor.positions = attribute(scene, primitive, "POSITION");
            cursor.indices = indices(scene, primitive);
          }
        }
      }
      const std::size_t count = face.corners.size() - 2;
      ASSERT_LE(cursor.next + 3 * count, cursor.indices.size());
      Vec3 vector{};
      double unsigned_area = 0;
      for (std::size_t t = 0; t < count; ++t, cursor.next += 3) {
        const Vec3 a = position(cursor.positions, cursor.indices[cursor.next]);
        const Vec3 b = position(cursor.positions, cursor.indices[cursor.next + 1]);
        const Vec3 c = position(cursor.positions, cursor.indices[cursor.next + 2]);
        const Vec3 n = cross(sub(b, a), sub(c, a));
        for (int k = 0; k < 3; ++k) vector[k] += 0.5 * n[k];
        unsigned_area += 0.5 * norm(n);
      }
      const Vec3 expected = newell(face.corners);
      const double size = size_of(face.corners);
      const double tolerance = 1e-5 * size * size;
      double error = 0;
      for (int k = 0; k < 3; ++k) error = std::max(error, std::abs(vector[k] - 0.5 * expected[k]));
      const double area = 0.5 * norm(expected);
      bool bad = error > tolerance;
      if (flatness_of(face.corners) <= 1e-5 * size) {
        ++planar_faces;
        bad = bad || std::abs(unsigned_area - area) > tolerance;
      }
      bad_faces += bad;
      polygon_area += area;
      triangulated_area += norm(vector);
    }
    EXPECT_EQ(bad_faces, 0u);
    EXPECT_NEAR(triangulated_area, polygon_area, 1e-6 * polygon_area);
    std::cout << "[ obj asset ] " << fs::relative(file, assets_folder).string() << ": "
              << faces.size() << " faces (" << polygons << " polygons, " << planar_faces
              << " planar), " << triangles << " triangles, area " << triangulated_area << " vs "
              << polygon_area << ", " << loaded.warnings.size() << " warnings\n";
    for (const std::string& warning : loaded.warnings) std::cout << "    " << warning << "\n";
  }
}

TEST(ObjAssets, SpiderTexturesWithWindowsPathsAreRead) {
  const fs::path file = assets_folder / "assimp/test/models/OBJ/spider.obj";
  ASSERT_TRUE(fs::exists(file)) << file << " is not there";
  const Loaded loaded = load(file);
  const auto& document = loaded.scene.document;
  EXPECT_EQ(document.images.size(), 5u) << all_warnings(loaded);
  for (const tinygltf::Image& image : document.images) {
    EXPECT_EQ(image.mimeType, "image/jpeg");
    EXPECT_EQ(image.uri.find('\\'), std::string::npos) << image.uri;
    EXPECT_FALSE(image.image.empty());
    EXPECT_EQ(fs::file_size(file.parent_path() / image.uri), image.image.size());
  }
  EXPECT_EQ(document.meshes.size(), 19u);
}

TEST(ObjAssets, ConcaveKeyholePolygonKeepsItsHole) {
  const fs::path file = assets_folder / "assimp/test/models/OBJ/concave_polygon.obj";
  ASSERT_TRUE(fs::exists(file)) << file << " is not there";
  const Loaded loaded = load(file);
  EXPECT_TRUE(loaded.warnings.empty()) << all_warnings(loaded);
  ASSERT_EQ(loaded.scene.document.meshes.size(), 1u);
  const auto& primitive = loaded.scene.document.meshes[0].primitives.at(0);
  EXPECT_EQ(indices(loaded.scene, primitive).size(), 3u * 64);
  EXPECT_EQ(primitive.attributes.count("NORMAL"), 1u);
  const std::vector<Face> faces = faces_of(file);
  ASSERT_EQ(faces.size(), 1u);
  // The outer loop minus the hole: the polygon's area, counted once.
  EXPECT_NEAR(area_sum(loaded.scene, primitive), 0.5 * norm(newell(faces[0].corners)), 1e-6);
}

}  // namespace
}  // namespace curvify::test
