// curvify --meshopt: every file it writes is EXT_meshopt_compression-compressed, passes
// curvify-inspect (the tool reads each file back to check, as for --draco), and reads back to
// exactly the data of the uncompressed output (the codecs are lossless; the index codec may
// rotate a triangle's vertices, keeping its winding), on the bundled samples in every curved
// geometry and both placements; deterministic; --draco and --meshopt exclude each other.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "curvify/inspect.h"
#include "curvify/io.h"
#include "gltf_test_support.h"
#include "tool_run.h"

namespace curvify {
namespace {

namespace fs = std::filesystem;
using gltf_test::expect_same_data;
using tool_test::run;
using tool_test::text_of;

using MeshoptOutput = tool_test::SampleOutputTest;

// The curated models too: lossless, so one placement a geometry covers what quantization would
// make placement-dependent.
TEST_F(MeshoptOutput, EveryCuratedModelPassesTheInspector) {
  tool_test::convert_and_inspect_curated_data("--meshopt", tool_test::kOnePlacementEach, dir_);
}

TEST_F(MeshoptOutput, EveryBundledSamplePassesTheInspectorAndReadsBackExactly) {
  std::size_t files = 0;
  for (const char* geometry : {"hyperbolic", "elliptic", "spherical"})
    for (const char* placement : {"object", "world"}) {
      SCOPED_TRACE(std::string(geometry) + " " + placement);
      const std::string common = std::string(" -q -g ") + geometry + " --placement " + placement;
      const fs::path out = dir_ / (std::string(geometry) + "-" + placement);
      const fs::path plain = out.string() + "-plain";
      const fs::path report = out.string() + ".json";
      ASSERT_EQ(run("'" + samples_.string() + "' -o '" + out.string() + "' --meshopt" + common +
                        " --report '" + report.string() + "'",
                    dir_ / "log.txt"),
                0)
          << text_of(dir_ / "log.txt");
      ASSERT_EQ(
          run("'" + samples_.string() + "' -o '" + plain.string() + "'" + common, dir_ / "log.txt"),
          0)
          << text_of(dir_ / "log.txt");
      const auto j = nlohmann::json::parse(text_of(report));
      for (const auto& record : j["files"]) {
        ASSERT_EQ(record["status"], "ok") << record.dump();
        ASSERT_TRUE(record["placement_error"].is_number()) << record.dump();
        const fs::path file = record["output"].get<std::string>();
        const std::string bytes = text_of(file);
        EXPECT_NE(bytes.find("\"extensionsRequired\":[\"EXT_meshopt_compression\"]"),
                  std::string::npos);
        EXPECT_LT(bytes.size(), fs::file_size(plain / file.filename()));
        expect_same_data(file, plain / file.filename());
        for (const InspectCheck& c : inspect_scene(read_scene(file)).checks)
          EXPECT_TRUE(c.passed) << file << ": " << c.name << " " << c.max_error << " > " << c.limit;
        ++files;
      }
    }
  EXPECT_EQ(files,
            6 * std::size_t(
                    std::distance(fs::directory_iterator(samples_), fs::directory_iterator()) - 1))
      << "every .glb of samples/ (less its README)";
}

TEST_F(MeshoptOutput, OutputIsDeterministicAsGlbAndGltf) {
  const fs::path in = samples_ / "museum.glb";
  for (const char* ext : {"glb", "gltf"}) {
    const fs::path a = dir_ / "a" / (std::string("m.") + ext), b = dir_ / "b" / a.filename();
    fs::create_directories(a.parent_path());
    fs::create_directories(b.parent_path());
    for (const fs::path& out : {a, b})
      ASSERT_EQ(run("'" + in.string() + "' -q --meshopt -o '" + out.string() + "'", dir_ / "log"),
                0)
          << text_of(dir_ / "log");
    EXPECT_EQ(text_of(a), text_of(b)) << ext;
    if (std::string(ext) == "gltf") {
      EXPECT_EQ(text_of(dir_ / "a/m.bin"), text_of(dir_ / "b/m.bin"));
      EXPECT_NE(text_of(a).find("\"fallback\": true"), std::string::npos);
    }
    EXPECT_TRUE(inspect_scene(read_scene(a)).passed());
  }
}

TEST_F(MeshoptOutput, DracoAndMeshoptTogetherAreAUsageError) {
  const fs::path out = dir_ / "x.glb";
  EXPECT_EQ(run("'" + (samples_ / "lattice.glb").string() + "' -o '" + out.string() +
                    "' --draco --meshopt",
                dir_ / "log.txt"),
            1)
      << text_of(dir_ / "log.txt");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace curvify
