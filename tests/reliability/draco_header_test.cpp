// Draco headers that declare far more faces or points than their data holds: libdraco
// allocates from these counts before it reads the data (a fuzzer finding: a 64 KiB input
// made it ask for 102 GB), so the reader refuses them against the memory budget first.
// read_draco_counts is checked against libdraco's own encoder for every encoding method.
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>

#include "io_internal.h"
#include "reliability_support.h"

namespace curvify::fuzz {
// fuzz/draco_fuzzer.cpp: the .glb around a fuzzer input (its first byte picks the attributes).
std::vector<std::uint8_t> draco_glb(const std::uint8_t* data, std::size_t size);
}  // namespace curvify::fuzz

namespace curvify::reliability {
namespace {

std::vector<std::uint8_t> bytes(std::initializer_list<int> values) {
  std::vector<std::uint8_t> out;
  for (int v : values) out.push_back(std::uint8_t(v));
  return out;
}

class DracoHeader : public ::testing::Test {
 protected:
  std::string error_of(const std::vector<std::uint8_t>& payload) {
    const fs::path file = dir_ / "draco.glb";
    std::vector<std::uint8_t> input{0};  // NORMAL and POSITION, 8-bit indices
    input.insert(input.end(), payload.begin(), payload.end());
    write_bytes(file, fuzz::draco_glb(input.data(), input.size()));
    const std::string e = read_error(file);
    EXPECT_ONE_LINE_ERROR(e, file);
    return e;
  }
  TempDir dir_;
};

TEST_F(DracoHeader, SequentialMeshDeclaringFourBillionPoints) {
  // Version 2.2, triangular mesh, sequential; 0 faces, 2^32 - 1 points (varints).
  const auto payload =
      bytes({'D', 'R', 'A', 'C', 'O', 2, 2, 1, 0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F, 1, 0});
  const auto counts = io::read_draco_counts(payload);
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->points, 4294967295u);
  const std::string e = error_of(payload);
  EXPECT_CONTAINS(e, "meshes[0].primitives[0]: KHR_draco_mesh_compression");
  EXPECT_CONTAINS(e, "declares 0 faces and 4294967295 points");
  EXPECT_CONTAINS(e, "exceed the limit of");
}

TEST_F(DracoHeader, EdgebreakerMeshDeclaringSevenHundredMillionFaces) {
  // Version 2.2, Edgebreaker, standard traversal; 3 vertices, 700,000,000 faces.
  const auto payload =
      bytes({'D', 'R', 'A', 'C', 'O', 2, 2, 1, 1, 0, 0, 0, 3, 0x80, 0xCE, 0xE4, 0xCD, 0x02, 0});
  const auto counts = io::read_draco_counts(payload);
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->faces, 700000000u);
  EXPECT_CONTAINS(error_of(payload), "declares 700000000 faces and 3 points");
}

TEST_F(DracoHeader, KdTreePointCloudAndOldFixedWidthCounts) {
  // Point cloud, kd-tree, version 2.3: an int32 count.
  const auto cloud = bytes({'D', 'R', 'A', 'C', 'O', 2, 3, 0, 1, 0, 0, 0xFF, 0xFF, 0xFF, 0x7F});
  ASSERT_TRUE(io::read_draco_counts(cloud));
  EXPECT_EQ(io::read_draco_counts(cloud)->points, 2147483647u);
  EXPECT_FALSE(io::read_draco_counts(cloud)->mesh);
  // Version 1.2 sequential mesh: counts are fixed 32-bit numbers, not varints.
  const auto old = bytes({'D', 'R', 'A', 'C', 'O', 1, 2, 1, 0, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0x80});
  ASSERT_TRUE(io::read_draco_counts(old));
  EXPECT_EQ(io::read_draco_counts(old)->faces, 5u);
  EXPECT_EQ(io::read_draco_counts(old)->points, 0x80000000u);
  EXPECT_CONTAINS(error_of(old), "declares 5 faces and 2147483648 points");
}

TEST_F(DracoHeader, MetadataIsSkippedToReachTheCounts) {
  // Version 2.2 with the metadata flag: one attribute block (an entry "a" of one byte and a
  // nested block "b"), an empty geometry block, then 0 faces and 2^28 points.
  const auto payload =
      bytes({'D', 'R',  'A',  'C',  'O',  2,    2, 1, 0,   0x00, 0x80, 1,
             0,   1,    1,    'a',  1,    42,   1, 1, 'b', 0,    0,  // attribute metadata
             0,   0,                                                 // geometry metadata
             0,   0x80, 0x80, 0x80, 0x80, 0x01, 1});
  const auto counts = io::read_draco_counts(payload);
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->faces, 0u);
  EXPECT_EQ(counts->points, 1u << 28);
  EXPECT_CONTAINS(error_of(payload), "declares 0 faces and 268435456 points");
}

TEST_F(DracoHeader, UnreadableHeadersAreLeftToLibdraco) {
  EXPECT_FALSE(io::read_draco_counts(bytes({'D', 'R', 'A', 'C'})));
  EXPECT_FALSE(
      io::read_draco_counts(bytes({'D', 'R', 'A', 'C', 'O', 2, 2, 1, 0, 0, 0, 0xFF, 0xFF})));
  EXPECT_FALSE(io::read_draco_counts(bytes({'D', 'R', 'A', 'C', 'O', 2, 2, 7, 0, 0, 0, 0, 0})));
  // libdraco refuses them with its own message.
  EXPECT_CONTAINS(error_of(bytes({'D', 'R', 'A', 'C', 'O', 2, 2, 1, 0, 0, 0, 0xFF, 0xFF})),
                  "Draco");
}

// What libdraco's encoder writes, for a 4 x 4 grid (32 faces, 25 points), in every method.
TEST_F(DracoHeader, CountsAgreeWithLibdracosEncoder) {
  draco::TriangleSoupMeshBuilder builder;
  const int n = 4;
  builder.Start(2 * n * n);
  const int position =
      builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  int face = 0;
  auto corner = [](int i, int j) { return draco::Vector3f(float(i), float(j), 0.f); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      builder.SetAttributeValuesForFace(position, draco::FaceIndex(face++), corner(i, j).data(),
                                        corner(i + 1, j).data(), corner(i + 1, j + 1).data());
      builder.SetAttributeValuesForFace(position, draco::FaceIndex(face++), corner(i, j).data(),
                                        corner(i + 1, j + 1).data(), corner(i, j + 1).data());
    }
  const std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
  ASSERT_TRUE(mesh);
  for (const int method : {draco::MESH_SEQUENTIAL_ENCODING, draco::MESH_EDGEBREAKER_ENCODING}) {
    for (const int speed : {0, 5, 10}) {
      draco::Encoder encoder;
      encoder.SetEncodingMethod(method);
      encoder.SetSpeedOptions(speed, speed);
      draco::EncoderBuffer out;
      ASSERT_TRUE(encoder.EncodeMeshToBuffer(*mesh, &out).ok());
      const std::span<const std::uint8_t> data(reinterpret_cast<const std::uint8_t*>(out.data()),
                                               out.size());
      const auto counts = io::read_draco_counts(data);
      ASSERT_TRUE(counts) << method << " " << speed;
      EXPECT_TRUE(counts->mesh);
      EXPECT_EQ(counts->faces, 32u) << method << " " << speed;
      EXPECT_EQ(counts->points, 25u) << method << " " << speed;
    }
  }
  // A point cloud of the same points, sequential and kd-tree.
  draco::PointCloud cloud;
  cloud.set_num_points(25);
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  const int id = cloud.AddAttribute(ga, true, 25);
  for (int p = 0; p < 25; ++p)
    cloud.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(p),
                                           corner(p / 5, p % 5).data());
  for (const int method :
       {draco::POINT_CLOUD_SEQUENTIAL_ENCODING, draco::POINT_CLOUD_KD_TREE_ENCODING}) {
    draco::Encoder encoder;
    encoder.SetEncodingMethod(method);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 11);
    draco::EncoderBuffer out;
    ASSERT_TRUE(encoder.EncodePointCloudToBuffer(cloud, &out).ok()) << method;
    const auto counts =
        io::read_draco_counts({reinterpret_cast<const std::uint8_t*>(out.data()), out.size()});
    ASSERT_TRUE(counts) << method;
    EXPECT_FALSE(counts->mesh);
    EXPECT_EQ(counts->points, 25u) << method;
  }
}

}  // namespace
}  // namespace curvify::reliability
