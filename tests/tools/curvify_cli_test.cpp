// The curvify command line, run as a process: exit codes, batches that go past bad files, the
// JSON report, deterministic shards, folder mirroring, never overwriting an input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "../convert/convert_checks.h"
#include "curvify/io.h"
#include "test_paths.h"

namespace curvify::test {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int code = -1;
  std::string output;  // stdout and stderr
};

// Runs the tool with the given arguments (already quoted), in `dir`.
ToolRun run(const std::string& args, const fs::path& dir = fs::temp_directory_path(),
            const std::string& stdin_text = "") {
  const fs::path log = dir / "cli.log";
  std::string command = "cd '" + dir.string() + "' && ";
  if (!stdin_text.empty()) {
    std::ofstream(dir / "stdin.txt") << stdin_text;
    command += "'" + std::string(CURVIFY_TOOL) + "' " + args + " < stdin.txt";
  } else {
    command += "'" + std::string(CURVIFY_TOOL) + "' " + args + " < /dev/null";
  }
  command += " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("curvify-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in" / "sub");
    write("in/a.glb", {}, 1);
    write("in/sub/b.gltf", {5, 0, 0}, 2);
    write("in/sub/c.glb", {0, 0, 5}, 3);
    std::ofstream(dir_ / "in" / "bad.glb") << "this is not a glb file";
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& name, Vec3 at, int n) {
    Scene s = empty_scene();
    add_node(s, add_mesh(s, grid(at, 4, n)), at);
    write_scene(s, dir_ / name);
  }
  fs::path dir_;
};

TEST_F(Cli, VersionAndHelp) {
  ToolRun r = run("--version", dir_);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("curvify 0."), std::string::npos) << r.output;
  r = run("--help", dir_);
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"--geometry", "hyperbolic",    "--placement", "object",     "--refine",
                        "adaptive",   "compact",       "--tolerance", "--max-edge", "--jobs",
                        "--shard",    "--inputs-from", "--report",    "--draco",    "--format",
                        "50000000",   "--max-memory",  "4G",          "130/143",    "SIGINT"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

TEST_F(Cli, UsageErrorsExitOneWithAReason) {
  for (const char* args : {"in/a.glb",                              // no -o
                           "in/a.glb -o x.glb --geometry flat",     // unknown geometry
                           "in/a.glb -o x.glb --radius 2 --fit 1",  // exclusive
                           "in/a.glb -o x.glb --refine none --tolerance 0.1",
                           "in/a.glb -o x.glb --refine finest",  // unknown refinement
                           "in/a.glb in/sub/c.glb -o x.glb",     // several inputs need a folder
                           "in/a.glb -o x.txt",                  // not .glb/.gltf
                           "in/a.glb -o x.glb --format gltf",    // contradiction
                           "in/a.glb -o x.glb --shard 0/3", "in/a.glb -o x.glb --shard 4/3",
                           "in/a.glb -o x.glb --radius -1", "-o out",  // no inputs
                           "empty -o out"}) {
    if (std::string(args) == "empty -o out") fs::create_directories(dir_ / "empty");
    const ToolRun r = run(args, dir_);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.output;
    EXPECT_FALSE(r.output.empty()) << args;
    EXPECT_FALSE(fs::exists(dir_ / "x.glb")) << args;
  }
}

TEST_F(Cli, OneFile) {
  const auto start = std::chrono::steady_clock::now();
  const ToolRun r = run("in/a.glb -o out.gltf", dir_);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.code, 0) << r.output;
  const Scene s = read_scene(dir_ / "out.gltf");
  EXPECT_TRUE(s.document.extensions.count(std::string(curved_space::kExtension)));
  const CheckResult c =
      check_converted(s, s.document.extensions.at(std::string(curved_space::kExtension))
                             .Get("tolerance")
                             .GetNumberAsDouble());
  for (const auto& f : c.failures) ADD_FAILURE() << f;
  // A tiny file, start-up included (the requirement is well under 0.1 s; this bound leaves
  // room for a loaded test machine).
  EXPECT_LT(seconds, 1.0);
}

// --refine compact: the same tolerance met with fewer triangles than adaptive.
TEST_F(Cli, CompactRefinementWritesFewerTriangles) {
  write("far.glb", {15, 0, 0}, 2);
  int triangles[2];
  const char* modes[2] = {"adaptive", "compact"};
  for (int k = 0; k < 2; ++k) {
    const std::string out = std::string(modes[k]) + ".glb";
    const ToolRun r = run("far.glb -o " + out + " -q --radius 10 --tolerance 0.001 --refine " +
                              modes[k] + " --report " + out + ".json",
                          dir_);
    ASSERT_EQ(r.code, 0) << r.output;
    const auto report = nlohmann::json::parse(bytes(dir_ / (out + ".json")));
    triangles[k] = report["files"][0]["triangles_out"].get<int>();
    EXPECT_LE(report["files"][0]["max_deviation"].get<double>(), 0.001 * (1 + 1e-9));
    const Scene s = read_scene(dir_ / out);
    const CheckResult c = check_converted(s, 0.001);
    for (const auto& f : c.failures) ADD_FAILURE() << modes[k] << ": " << f;
  }
  EXPECT_GT(triangles[0], 100);
  EXPECT_LT(triangles[1], triangles[0]);
}

TEST_F(Cli, BatchGoesPastABadFileAndReports) {
  const ToolRun r = run("in -o out --report report.json -j 2", dir_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.glb"), std::string::npos) << r.output;
  // Mirrored relative paths, .glb by default.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "a.glb"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "sub" / "b.glb"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "sub" / "c.glb"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "bad.glb"));
  const auto report = nlohmann::json::parse(bytes(dir_ / "report.json"));
  ASSERT_EQ(report["files"].size(), 4u);
  EXPECT_EQ(report["ok"], 3);
  EXPECT_EQ(report["failed"], 1);
  std::size_t failed = 0;
  for (const auto& f : report["files"]) {
    for (const char* key : {"input", "output", "status", "error", "triangles_in", "triangles_out",
                            "max_deviation", "seconds", "peak_memory"})
      EXPECT_TRUE(f.contains(key)) << key;
    if (f["status"] == "failed") {
      ++failed;
      EXPECT_NE(f["input"].get<std::string>().find("bad.glb"), std::string::npos);
      EXPECT_TRUE(f["error"].is_string());
    } else {
      EXPECT_EQ(f["status"], "ok");
      EXPECT_TRUE(f["error"].is_null());
      EXPECT_GE(f["triangles_out"].get<int>(), f["triangles_in"].get<int>());
      EXPECT_GT(f["triangles_in"].get<int>(), 0);
      EXPECT_TRUE(f["max_deviation"].is_number());
      EXPECT_GT(f["peak_memory"].get<double>(), 0);
    }
  }
  EXPECT_EQ(failed, 1u);
}

TEST_F(Cli, AllFailedExitsThree) {
  const ToolRun r = run("in/bad.glb -o out.glb", dir_);
  EXPECT_EQ(r.code, 3) << r.output;
  const ToolRun missing = run("in/missing.glb in/bad.glb -o out", dir_);
  EXPECT_EQ(missing.code, 3) << missing.output;
}

// docs/exit-codes.md: an output that is not per input (the report) is code 4.
TEST_F(Cli, UnwritableReportExitsFour) {
  const ToolRun r = run("in/a.glb -o out.glb --report no-such-folder/report.json", dir_);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("cannot write the report"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out.glb"));
}

TEST_F(Cli, NeverOverwritesAnInput) {
  const std::string before = bytes(dir_ / "in" / "a.glb");
  ToolRun r = run("in/a.glb -o in/a.glb", dir_);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("it is an input"), std::string::npos) << r.output;
  EXPECT_EQ(bytes(dir_ / "in" / "a.glb"), before);
  // A batch written into its own input folder: the output that would replace an input (b.gltf)
  // fails, the other (c.glb -> c.gltf, c.bin) is written; the inputs stay as they were.
  const std::string b_before = bytes(dir_ / "in" / "sub" / "b.gltf");
  const std::string b_bin = bytes(dir_ / "in" / "sub" / "b.bin");
  r = run("in/sub -o in/sub --format gltf", dir_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(bytes(dir_ / "in" / "sub" / "b.gltf"), b_before);
  EXPECT_EQ(bytes(dir_ / "in" / "sub" / "b.bin"), b_bin);
  EXPECT_TRUE(fs::exists(dir_ / "in" / "sub" / "c.gltf"));
}

// A .gltf output beside its input is fine when no file collides: its side files are named
// after the output (`curvify in/scene.gltf -o in/scene-h.gltf`).
TEST_F(Cli, GltfBesideItsInputWhenNothingCollides) {
  const std::string b_before = bytes(dir_ / "in" / "sub" / "b.gltf");
  const std::string b_bin = bytes(dir_ / "in" / "sub" / "b.bin");
  ToolRun r = run("in/sub/b.gltf -o in/sub/b-h.gltf", dir_);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "in" / "sub" / "b-h.bin"));
  EXPECT_EQ(bytes(dir_ / "in" / "sub" / "b.gltf"), b_before);
  EXPECT_EQ(bytes(dir_ / "in" / "sub" / "b.bin"), b_bin);
  EXPECT_NO_THROW(read_scene(dir_ / "in" / "sub" / "b-h.gltf"));
  // Run again: the previous output is replaced, not taken for an input.
  r = run("in/sub/b.gltf -o in/sub/b-h.gltf", dir_);
  EXPECT_EQ(r.code, 0) << r.output;
}

// An actual collision: the output's .bin or images would replace a file an input reads.
TEST_F(Cli, RefusesToReplaceAFileAnInputReads) {
  // x.gltf reads y.bin (written as y.gltf, then renamed).
  fs::rename(dir_ / "in" / "sub" / "b.gltf", dir_ / "in" / "sub" / "x.gltf");
  fs::rename(dir_ / "in" / "sub" / "b.bin", dir_ / "in" / "sub" / "y.bin");
  {
    std::string json = bytes(dir_ / "in" / "sub" / "x.gltf");
    json.replace(json.find("\"b.bin\""), 7, "\"y.bin\"");
    std::ofstream(dir_ / "in" / "sub" / "x.gltf", std::ios::binary) << json;
  }
  ASSERT_NO_THROW(read_scene(dir_ / "in" / "sub" / "x.gltf"));
  const std::string y_bin = bytes(dir_ / "in" / "sub" / "y.bin");
  ToolRun r = run("in/sub/x.gltf -o in/sub/y.gltf", dir_);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("y.bin"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reads"), std::string::npos) << r.output;
  EXPECT_EQ(bytes(dir_ / "in" / "sub" / "y.bin"), y_bin);
  EXPECT_FALSE(fs::exists(dir_ / "in" / "sub" / "y.gltf"));
  // An image an input reads, named like the output's images (<stem>_<i>.<ext>).
  fs::rename(dir_ / "in" / "sub" / "y.bin", dir_ / "in" / "sub" / "z_0.png");
  {
    std::string json = bytes(dir_ / "in" / "sub" / "x.gltf");
    json.replace(json.find("\"y.bin\""), 7, "\"z_0.png\"");
    std::ofstream(dir_ / "in" / "sub" / "x.gltf", std::ios::binary) << json;
  }
  r = run("in/sub/x.gltf -o in/sub/z.gltf", dir_);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("z_0.png"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "in" / "sub" / "z.gltf"));
  // .glb writes no side files: nothing collides.
  r = run("in/sub/x.gltf -o in/sub/z.glb", dir_);
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST_F(Cli, ShardsAreDisjointAndCoverTheBatch) {
  ASSERT_EQ(run("in -o full -q", dir_).code, 2);
  std::set<std::string> seen;
  for (int k = 1; k <= 3; ++k) {
    const std::string out = "shard" + std::to_string(k);
    const ToolRun r = run(
        "in -o " + out + " -q --shard " + std::to_string(k) + "/3 --report " + out + ".json", dir_);
    EXPECT_TRUE(r.code == 0 || r.code == 2 || r.code == 3) << r.output;
    const auto report = nlohmann::json::parse(bytes(dir_ / (out + ".json")));
    for (const auto& f : report["files"]) {
      const fs::path input = f["input"].get<std::string>();
      EXPECT_TRUE(seen.insert(input.filename().string()).second) << "twice: " << input;
      if (f["status"] == "ok") {
        const fs::path rel = fs::path(f["output"].get<std::string>()).lexically_relative(out);
        ASSERT_FALSE(rel.empty());
        EXPECT_EQ(bytes(dir_ / out / rel), bytes(dir_ / "full" / rel)) << rel;
      }
    }
  }
  EXPECT_EQ(seen.size(), 4u);
}

TEST_F(Cli, InputsFromStandardInput) {
  const ToolRun r = run("--inputs-from - -o out -q", dir_, "in/a.glb\n\nin/sub/c.glb\n");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "a.glb"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "sub" / "c.glb"));
}

TEST_F(Cli, QuietPrintsOnlyErrors) {
  const ToolRun r = run("in/a.glb -o out.glb -q --light-distance 5", dir_);
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(r.output.empty()) << r.output;
  const ToolRun bad = run("in/bad.glb -o out2.glb -q", dir_);
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.output.find("error"), std::string::npos);
}

TEST_F(Cli, MaxMemoryStopsAFileWithAClearErrorAndTheBatchGoesOn) {
  fs::create_directories(dir_ / "mem");
  std::ofstream(dir_ / "mem" / "a-small.obj") << "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n";
  // A 60 x 60 grid: 7200 triangles, more than the ~6355 that 1 MiB allows (165 bytes each).
  {
    std::ofstream big(dir_ / "mem" / "b-big.obj");
    const int n = 60;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) big << "v " << i << " 0 " << j << "\n";
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
        big << "f " << a << " " << b << " " << d << "\nf " << a << " " << d << " " << c << "\n";
      }
  }
  const std::string common = "mem -o out -j 1 --refine none --report report.json";
  const ToolRun r = run(common + " --max-memory 1M", dir_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "a-small.glb"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "b-big.glb"));
  const auto report = nlohmann::json::parse(bytes(dir_ / "report.json"));
  ASSERT_EQ(report["files"].size(), 2u);
  EXPECT_EQ(report["files"][0]["status"], "ok");
  EXPECT_EQ(report["files"][1]["status"], "failed");
  const std::string error = report["files"][1]["error"];
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  for (const char* part :
       {"b-big.obj", "7200 triangles", "memory budget of 1048576 bytes", "raise --max-memory"})
    EXPECT_NE(error.find(part), std::string::npos) << part << " not in: " << error;
  EXPECT_NE(r.output.find(error), std::string::npos) << r.output;
  // The default budget (4 GiB) converts it.
  EXPECT_EQ(run(common + " -q", dir_).code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "b-big.glb"));
}

TEST_F(Cli, MaxMemoryBoundsReading) {
  // in/a.glb is a few KiB: a 1 KiB budget refuses the file itself, and says how to raise it.
  const ToolRun r = run("in/a.glb -o out.glb --max-memory 1K", dir_);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("a.glb"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the --max-memory budget, 1 KiB; raise --max-memory"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out.glb"));
  for (const char* size : {"0", "1x", "-5M", "1.5G", "99999999999T"}) {
    const ToolRun bad = run(std::string("in/a.glb -o out.glb --max-memory ") + size, dir_);
    EXPECT_EQ(bad.code, 1) << size << "\n" << bad.output;
    EXPECT_NE(bad.output.find("--max-memory"), std::string::npos) << bad.output;
  }
  EXPECT_EQ(run("in/a.glb -o out.glb -q --max-memory 1536m", dir_).code, 0);
  EXPECT_EQ(run("in/a.glb -o out.glb -q --max-memory 2GiB", dir_).code, 0);
}

}  // namespace
}  // namespace curvify::test
