// curvify --draco: every compressed file it writes passes curvify-inspect (the quantization is
// chosen for it, and the tool reads each file back to check), on the bundled samples in every
// curved geometry and both placements; too coarse --draco-bits fail the file and remove it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "curvify/inspect.h"
#include "curvify/io.h"
#include "tool_run.h"

namespace curvify {
namespace {

namespace fs = std::filesystem;
using tool_test::run;
using tool_test::text_of;

using DracoOutput = tool_test::SampleOutputTest;

TEST_F(DracoOutput, EveryBundledSamplePassesTheInspector) {
  std::size_t files = 0;
  for (const char* geometry : {"hyperbolic", "elliptic", "spherical"})
    for (const char* placement : {"object", "world"}) {
      SCOPED_TRACE(std::string(geometry) + " " + placement);
      const fs::path out = dir_ / (std::string(geometry) + "-" + placement);
      const fs::path report = out.string() + ".json";
      ASSERT_EQ(
          run("'" + samples_.string() + "' -o '" + out.string() + "' --draco -q -g " + geometry +
                  " --placement " + placement + " --report '" + report.string() + "'",
              dir_ / "log.txt"),
          0)
          << text_of(dir_ / "log.txt");
      const auto j = nlohmann::json::parse(text_of(report));
      for (const auto& record : j["files"]) {
        ASSERT_EQ(record["status"], "ok") << record.dump();
        ASSERT_TRUE(record["placement_error"].is_number()) << record.dump();
        const Scene back = read_scene(record["output"].get<std::string>());
        // Compressed indeed (the reader decodes Draco and drops the extension from the scene).
        EXPECT_NE(text_of(record["output"].get<std::string>())
                      .find("\"extensionsRequired\":[\"KHR_draco_mesh_compression\"]"),
                  std::string::npos);
        const InspectReport inspected = inspect_scene(back);
        for (const InspectCheck& c : inspected.checks) {
          EXPECT_TRUE(c.passed) << record["output"] << ": " << c.name << " " << c.max_error << " > "
                                << c.limit;
          if (c.name == "placement_rule") {
            EXPECT_DOUBLE_EQ(c.max_error, record["placement_error"].get<double>());
          }
        }
        ++files;
      }
    }
  EXPECT_EQ(files,
            6 * std::size_t(
                    std::distance(fs::directory_iterator(samples_), fs::directory_iterator()) - 1))
      << "every .glb of samples/ (less its README)";
}

// The curated third-party models (tests/data), every curved geometry; both placements, except
// under the sanitizers, where each geometry takes one placement to keep the suite's time (the
// sweep, tests/inspect/conformance.sh, adds hyperbolic Draco output there too).
TEST_F(DracoOutput, EveryCuratedModelPassesTheInspector) {
#ifdef CURVIFY_TEST_SANITIZED
  tool_test::convert_and_inspect_curated_data("--draco", tool_test::kOnePlacementEach, dir_);
#else
  tool_test::convert_and_inspect_curated_data("--draco", tool_test::kBothPlacements, dir_);
#endif
}

TEST_F(DracoOutput, TooCoarseBitsFailTheFileAndRemoveIt) {
  const fs::path in = samples_ / "museum.glb", out = dir_ / "coarse.glb";
  const int code = run("'" + in.string() + "' -o '" + out.string() +
                           "' --draco --draco-bits position=12,normal=8,4d=12",
                       dir_ / "log.txt");
  const std::string log = text_of(dir_ / "log.txt");
  EXPECT_EQ(code, 3) << log;  // the only input failed
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(log.find("museum.glb: its Draco-compressed output"), std::string::npos) << log;
  EXPECT_NE(log.find("--draco-bits"), std::string::npos) << log;
  // Lossless floats pass, like the default.
  EXPECT_EQ(run("'" + in.string() + "' -o '" + out.string() +
                    "' --draco --draco-bits position=lossless,normal=lossless,4d=lossless",
                dir_ / "log.txt"),
            0)
      << text_of(dir_ / "log.txt");
  EXPECT_TRUE(inspect_scene(read_scene(out)).passed());
}

TEST_F(DracoOutput, DracoBitsUsageErrors) {
  const std::string in =
      "'" + (samples_ / "lattice.glb").string() + "' -o '" + (dir_ / "x.glb").string() + "' ";
  for (const char* bad : {"--draco-bits position=14",          // without --draco
                          "--draco --draco-bits pos=14",       // unknown kind
                          "--draco --draco-bits position=31",  // out of range
                          "--draco --draco-bits normal=fine",  // not a number
                          "--draco --draco-bits position"}) {  // no value
    EXPECT_EQ(run(in + bad, dir_ / "log.txt"), 1) << bad << ": " << text_of(dir_ / "log.txt");
    EXPECT_FALSE(fs::exists(dir_ / "x.glb")) << bad;
  }
}

}  // namespace
}  // namespace curvify
