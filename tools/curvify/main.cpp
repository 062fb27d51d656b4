// curvify: converts Euclidean glTF/GLB/OBJ scenes into elliptic, spherical or hyperbolic space
// (docs/cli.md). Options go into BatchOptions, bad combinations are refused with one line,
// then the batch runs. Exit codes (docs/exit-codes.md): 0 ok, 1 usage, 2 some inputs failed,
// 3 every input failed, 4 the report could not be written, 130/143/129 stopped by
// SIGINT/SIGTERM/SIGHUP.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "batch.h"
#include "stop_signals.h"

using namespace curvify;
using namespace curvify::tool;

namespace {

std::vector<std::filesystem::path> read_list(const std::string& from) {
  std::vector<std::filesystem::path> out;
  std::ifstream file;
  std::istream* in = &std::cin;
  if (from != "-") {
    file.open(from);
    if (!file) throw UsageError("--inputs-from " + from + ": cannot open");
    in = &file;
  }
  for (std::string line; std::getline(*in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) out.emplace_back(line);
  }
  return out;
}

// --draco-bits KIND=BITS[,KIND=BITS...] into the writer's Draco options (docs/cli.md).
void parse_draco_bits(const std::string& spec, DracoOptions& draco) {
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, end - start);
    const std::size_t eq = item.find('=');
    const std::string kind = item.substr(0, eq),
                      value = eq == std::string::npos ? "" : item.substr(eq + 1);
    int* target = kind == "position"   ? &draco.position_bits
                  : kind == "normal"   ? &draco.normal_bits
                  : kind == "texcoord" ? &draco.texcoord_bits
                  : kind == "color"    ? &draco.color_bits
                  : kind == "4d"       ? &draco.generic_bits
                                       : nullptr;
    if (!target)
      throw UsageError("--draco-bits " + spec + ": unknown kind '" + kind +
                       "' (position, normal, texcoord, color, 4d)");
    char* rest = nullptr;
    const long bits = std::strtol(value.c_str(), &rest, 10);
    if (value == "auto")
      *target = DracoOptions::kAutoBits;
    else if (value == "lossless")
      *target = 0;
    else if (!value.empty() && *rest == 0 && bits >= 1 && bits <= 30)
      *target = int(bits);
    else
      throw UsageError("--draco-bits " + spec + ": " + kind + "=" + value +
                       ": expected 1 to 30, lossless or auto");
    start = end + 1;
  }
}

}  // namespace

// Long by design: one declaration a command-line option (the --help text and docs/cli.md read
// alike in this order), then their checks; the work is in plan_jobs and run_batch.
int main(int argc, char** argv) {
  block_stop_signals();  // before any thread: the batch's watcher thread takes them
  CLI::App app{"curvify " CURVIFY_VERSION
               ": puts Euclidean glTF/GLB/OBJ scenes into curved space (docs/cli.md).\n"
               "Exit codes (docs/exit-codes.md): 0 ok, 1 usage, 2 some inputs failed, 3 every "
               "input failed, 4 the report could not be written, 130/143/129 stopped by "
               "SIGINT/SIGTERM/SIGHUP.\n"
               "SIGINT, SIGTERM or SIGHUP: the files in progress finish, no new one starts, "
               "the report lists the rest as cancelled; a second signal stops at once (the "
               "files in progress are not written, temporary files are removed).",
               "curvify"};
  app.set_version_flag("--version", "curvify " CURVIFY_VERSION);
  app.get_formatter()->column_width(34);

  std::vector<std::string> inputs;
  std::string output, geometry = "hyperbolic", placement = "object", refine = "adaptive";
  std::optional<double> radius, fit, tolerance, max_edge;
  std::string format, inputs_from, shard, report;
  double light_distance = 0;
  std::size_t max_triangles = ConvertOptions{}.max_triangles;
  std::uint64_t max_memory = std::uint64_t(4) << 30;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  unsigned threads = 0;  // 0: all cores, shared among the files converted at once
  bool draco = false, meshopt = false, no_gpu_order = false, quiet = false, verbose = false,
       external = false;

  app.add_option("inputs", inputs,
                 "Input .gltf, .glb, .obj files or folders (searched "
                 "recursively)");
  app.add_option("-o,--output", output,
                 "Output file (.glb or .gltf) for one input; a folder for several inputs or a "
                 "folder, mirroring their relative paths")
      ->required();
  app.add_option("-g,--geometry", geometry, "euclidean, elliptic, spherical or hyperbolic")
      ->capture_default_str()
      ->check(CLI::IsMember({"euclidean", "elliptic", "spherical", "hyperbolic"}));
  auto* radius_opt = app.add_option("-r,--radius", radius,
                                    "Curvature radius R in source units (default: see --fit)");
  app.add_option("--fit", fit,
                 "Choose R so that the farthest vertex lies at this curved distance (default 1)")
      ->excludes(radius_opt);
  app.add_option("--placement", placement,
                 "object (nodes become isometries, scale baked) or world (world transforms "
                 "baked, hierarchy flattened)")
      ->capture_default_str()
      ->check(CLI::IsMember({"object", "world"}));
  app.add_option("--refine", refine,
                 "adaptive, compact (adaptive, then merges triangles where the tolerance allows: "
                 "fewer triangles, about 4.5 to 6 times the time), uniform or none")
      ->capture_default_str()
      ->check(CLI::IsMember({"adaptive", "compact", "uniform", "none"}));
  app.add_option("--tolerance", tolerance,
                 "Largest deviation of a drawn triangle, source units (default 0.001 x the "
                 "scene's bounding-box diagonal)");
  app.add_option("--max-edge", max_edge, "Largest geodesic edge length, source units");
  app.add_option("--max-triangles", max_triangles,
                 "Stop with an error when a scene would need more triangles")
      ->capture_default_str();
  app.add_option("--max-memory", max_memory,
                 "Memory budget of one file (512M, 4G; K/M/G/T = 2^10..2^40 bytes): bounds the "
                 "data read and, at " +
                     std::to_string(kBytesPerOutputTriangle) +
                     " bytes an output triangle, refinement; with --jobs N up to N times this")
      ->transform(CLI::AsSizeValue(false))
      ->default_str("4G");
  app.add_option("--light-distance", light_distance,
                 "Distance (source units) of the point light that replaces a directional light "
                 "(default 0: twice the scene's radius)")
      ->capture_default_str();
  app.add_option("--format", format, "Output format for folders: glb or gltf (default glb)")
      ->check(CLI::IsMember({"glb", "gltf"}));
  auto* draco_opt =
      app.add_flag("--draco", draco, "Compress meshes with KHR_draco_mesh_compression");
  std::string draco_bits;
  app.add_option(
         "--draco-bits", draco_bits,
         "Draco quantization: KIND=BITS,... with KIND position, normal, texcoord, color, 4d "
         "and BITS 1-30, lossless, or auto (the fewest bits that keep the file within "
         "curvify-inspect's float limits); defaults position=auto,normal=auto,texcoord=12,"
         "color=8,4d=auto")
      ->needs(draco_opt);
  app.add_flag("--meshopt", meshopt,
               "Compress buffer views with EXT_meshopt_compression (lossless; instead of --draco)")
      ->excludes(draco_opt);
  app.add_flag("--no-gpu-order", no_gpu_order,
               "Keep the refinement's order of triangles and vertices (default: reordered for "
               "the GPU's vertex cache and fetch)");
  app.add_option("-j,--jobs", jobs, "Files converted in parallel")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", threads,
                 "Threads for each file: meshes refine in parallel, large primitives port in "
                 "pieces; the output is the same for every count [all cores, shared among "
                 "--jobs]")
      ->check(CLI::PositiveNumber);
  app.add_option("--inputs-from", inputs_from,
                 "Read more inputs from FILE, one a line ('-': stdin)");
  app.add_option("--shard", shard, "Convert only share K of N (K/N, 1 <= K <= N) of the inputs");
  app.add_option("--report", report, "Write a JSON report, one record a file");
  app.add_flag("--allow-external-uris", external,
               "Let glTF files reference files outside their folder (absolute paths, '..')");
  auto* quiet_opt = app.add_flag("-q,--quiet", quiet, "Print errors only");
  app.add_flag("-v,--verbose", verbose, "Print a line per converted file")->excludes(quiet_opt);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }

  BatchOptions o;
  try {
    for (const auto& i : inputs) o.inputs.emplace_back(i);
    if (!inputs_from.empty())
      for (auto& p : read_list(inputs_from)) o.inputs.push_back(std::move(p));
    o.output = output;
    if (!format.empty()) o.format = format;
    o.convert.geometry = *parse_geometry(geometry);
    o.convert.placement = *parse_placement(placement);
    o.convert.refine = *parse_refine(refine);
    o.convert.radius = radius;
    o.convert.fit_distance = fit;
    o.convert.tolerance = tolerance;
    o.convert.max_edge = max_edge;
    o.convert.max_triangles = max_triangles;
    o.convert.directional_light_distance = light_distance;
    o.convert.gpu_order = !no_gpu_order;
    auto positive = [](const std::optional<double>& v, const char* name) {
      if (v && !(*v > 0 && std::isfinite(*v)))
        throw UsageError(std::string(name) + " must be a positive number");
    };
    positive(radius, "--radius");
    positive(fit, "--fit");
    positive(tolerance, "--tolerance");
    positive(max_edge, "--max-edge");
    if (!(light_distance >= 0)) throw UsageError("--light-distance must be 0 or positive");
    if (max_triangles == 0) throw UsageError("--max-triangles must be positive");
    if (max_memory == 0) throw UsageError("--max-memory must be positive, e.g. 512M or 4G");
    o.read.max_bytes = max_memory;
    o.convert.max_memory = max_memory;
    if (o.convert.refine == Refine::none && (tolerance || max_edge))
      throw UsageError("--tolerance and --max-edge have no effect with --refine none");
    o.read.allow_external_uris = external;
    o.write.draco.enabled = draco;
    o.write.meshopt.enabled = meshopt;
    if (!draco_bits.empty()) parse_draco_bits(draco_bits, o.write.draco);
    o.jobs = jobs;
    o.threads = threads;
    if (!shard.empty()) {
      unsigned k = 0, n = 0;
      char extra = 0;
      if (std::sscanf(shard.c_str(), "%u/%u%c", &k, &n, &extra) != 2 || n == 0 || k == 0 || k > n)
        throw UsageError("--shard " + shard + ": expected K/N with 1 <= K <= N, e.g. 2/8");
      o.shard_index = k - 1, o.shard_count = n;
    }
    if (!report.empty()) o.report = report;
    o.quiet = quiet;
    o.verbose = verbose;
    std::vector<Job> jobs_list = plan_jobs(o);
    return run_batch(o, std::move(jobs_list));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "curvify: %s (see --help)\n", e.what());
    return kUsage;
  }
}
