// curvify-inspect FILE... [--json]: checks converted files against docs/format.md and
// reports their distortion. Exit codes (docs/exit-codes.md): 0 every check holds, 1 usage,
// 2 a check failed, 3 a file could not be read or is not a curved-space file.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "curvify/inspect.h"
#include "curvify/io.h"

namespace {
constexpr int kOk = 0, kUsage = 1, kCheckFailed = 2, kUnreadable = 3;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Checks curved-space glTF files (CURVIFY_curved_space) and reports distortion.\n"
      "Exit codes (docs/exit-codes.md): 0 all checks pass, 1 usage, 2 a check failed, "
      "3 unreadable or not curved.",
      "curvify-inspect"};
  std::vector<std::string> files;
  bool json = false, allow_external = false;
  curvify::InspectOptions options;
  app.add_option("FILE", files, "converted .glb/.gltf files")->required();
  app.add_flag("--json", json, "one JSON object a line per file, for pipelines");
  app.add_option("--float-tolerance", options.float_tolerance,
                 "allowance of the manifold and placement checks, relative to coordinate size")
      ->capture_default_str();
  std::string reference;
  app.add_option("--reference", reference,
                 "the Euclidean input FILE was converted from: also check that its closed meshes "
                 "stay closed (one FILE only)");
  app.add_flag("--allow-external-uris", allow_external, "resolve URIs outside the file's folder");
  app.set_version_flag("--version", "curvify-inspect 0.1.0");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (106, 109, ...) are not ours: help and version are 0, the rest usage.
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  if (!reference.empty() && files.size() != 1) {
    std::fprintf(stderr, "curvify-inspect: --reference needs exactly one FILE (see --help)\n");
    return kUsage;
  }

  int status = kOk;
  curvify::Scene reference_scene;
  if (!reference.empty()) {
    try {
      curvify::ReadOptions read;
      read.allow_external_uris = allow_external;
      reference_scene = curvify::read_scene(reference, read);
      options.reference = &reference_scene;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "curvify-inspect: %s\n", e.what());
      return kUnreadable;
    }
  }
  for (const auto& file : files) {
    try {
      curvify::ReadOptions read;
      read.allow_external_uris = allow_external;
      const curvify::Scene scene = curvify::read_scene(file, read);
      const curvify::InspectReport report = curvify::inspect_scene(scene, options);
      const std::string text =
          json ? curvify::report_to_json(report) + "\n" : curvify::report_to_text(report);
      std::fputs(text.c_str(), stdout);
      if (!report.passed()) status = std::max(status, kCheckFailed);
    } catch (const std::exception& e) {
      if (json) {
        const nlohmann::ordered_json record = {
            {"file", file}, {"passed", false}, {"error", e.what()}};
        std::printf("%s\n", record.dump().c_str());
      }
      std::fprintf(stderr, "curvify-inspect: %s\n", e.what());
      status = kUnreadable;
    }
  }
  return status;
}
