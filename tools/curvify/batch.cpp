#include "batch.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "memory.h"

namespace curvify::tool {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

bool is_input_file(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  return ext == ".gltf" || ext == ".glb" || ext == ".obj";
}

fs::path normal(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

fs::path common_ancestor(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) return {};
  fs::path common = dirs.front();
  for (const fs::path& d : dirs) {
    fs::path next;
    auto a = common.begin(), b = d.begin();
    for (; a != common.end() && b != d.end() && *a == *b; ++a, ++b) next /= *a;
    common = next;
  }
  return common;
}

}  // namespace

std::vector<Job> plan_jobs(const BatchOptions& o) {
  if (o.inputs.empty()) throw UsageError("no inputs (give files or folders, or --inputs-from)");
  if (o.output.empty()) throw UsageError("-o OUTPUT is required");
  std::error_code ec;
  const bool output_is_dir = fs::is_directory(o.output, ec);
  const std::string out_string = o.output.string();
  const bool output_looks_dir = !out_string.empty() && (out_string.back() == '/');
  std::vector<Job> jobs;
  const bool single = o.inputs.size() == 1 && !fs::is_directory(o.inputs[0], ec) &&
                      !output_is_dir && !output_looks_dir;
  if (single) {
    const std::string ext = lower(o.output.extension().string());
    if (ext != ".glb" && ext != ".gltf")
      throw UsageError("-o " + out_string +
                       ": for one input OUTPUT is a .glb or .gltf file (or an existing folder)");
    if (o.format && "." + *o.format != ext)
      throw UsageError("--format " + *o.format + " contradicts -o " + out_string);
    jobs.push_back({o.inputs[0], o.output, {}});
  } else {
    const std::string out_ext = lower(o.output.extension().string());
    if ((fs::exists(o.output, ec) && !output_is_dir) ||
        (!output_is_dir && (out_ext == ".glb" || out_ext == ".gltf")))
      throw UsageError("-o " + out_string +
                       ": with several inputs or a folder, OUTPUT must be a folder");
    const std::string ext = "." + o.format.value_or("glb");
    const fs::path out_abs = normal(o.output);
    std::vector<fs::path> files, bases;
    std::set<fs::path> seen;
    for (const fs::path& in : o.inputs) {
      const fs::path abs = normal(in);
      if (fs::is_directory(in, ec)) {
        bases.push_back(o.inputs.size() == 1 ? abs : abs.parent_path());
        std::vector<fs::path> found;
        for (auto it = fs::recursive_directory_iterator(
                 in, fs::directory_options::skip_permission_denied, ec);
             it != fs::recursive_directory_iterator(); it.increment(ec)) {
          if (ec) break;
          const fs::path p = normal(it->path());
          if (it->is_directory(ec) && p == out_abs) {
            it.disable_recursion_pending();  // never convert our own outputs again
            continue;
          }
          if (it->is_regular_file(ec) && is_input_file(p)) found.push_back(p);
        }
        std::sort(found.begin(), found.end());
        for (const fs::path& p : found)
          if (seen.insert(p).second) files.push_back(p);
      } else {
        bases.push_back(abs.parent_path());
        if (seen.insert(abs).second) files.push_back(abs);
      }
    }
    if (files.empty()) throw UsageError("no .gltf, .glb or .obj files in the inputs");
    const fs::path base = common_ancestor(bases);
    std::map<fs::path, fs::path> produced;  // output -> input
    for (const fs::path& f : files) {
      fs::path rel = f.lexically_relative(base);
      if (rel.empty() || *rel.begin() == "..") rel = f.filename();
      Job job{f, o.output / rel.replace_extension(ext), {}};
      const auto [it, fresh] = produced.emplace(normal(job.output), f);
      if (!fresh)
        job.error = f.string() + ": its output " + job.output.string() +
                    " is also the output of " + it->second.string() + "; convert it separately";
      jobs.push_back(std::move(job));
    }
  }
  // Never overwrite an input: not the file itself, and no .gltf (which writes a .bin and images
  // beside it) into a folder that holds an input.
  std::set<fs::path> inputs, input_dirs;
  for (const Job& j : jobs) inputs.insert(normal(j.input)), input_dirs.insert(normal(j.input).parent_path());
  for (Job& j : jobs) {
    if (!j.error.empty()) continue;
    const fs::path out = normal(j.output);
    if (inputs.count(out))
      j.error = j.input.string() + ": refusing to overwrite the input " + out.string();
    else if (lower(out.extension().string()) == ".gltf" && input_dirs.count(out.parent_path()))
      j.error = j.input.string() + ": refusing to write .gltf into " +
                out.parent_path().string() +
                ", which holds an input (its .bin and images could overwrite input files); "
                "choose another folder or .glb";
  }
  // Shard: every N-th job of the full, ordered list.
  std::vector<Job> mine;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (i % o.shard_count == o.shard_index) mine.push_back(std::move(jobs[i]));
  return mine;
}

namespace {

struct Record {
  std::string status = "failed", error;
  std::size_t triangles_in = 0, triangles_out = 0, vertices_in = 0, vertices_out = 0;
  std::size_t warnings = 0, peak_memory = 0;
  std::optional<double> max_deviation;
  double seconds = 0, radius = 0;
};

class Console {
 public:
  Console(const BatchOptions& o, std::size_t total)
      : quiet_(o.quiet), bar_(!o.quiet && total > 1 && isatty(STDERR_FILENO)), total_(total) {}
  void message(const std::string& line, bool is_error = false) {
    if (quiet_ && !is_error) return;
    std::lock_guard lock(mutex_);
    if (bar_) std::fputs("\r\033[K", stderr);
    std::fprintf(stderr, "curvify: %s\n", line.c_str());
    draw();
  }
  void done(bool failed) {
    std::lock_guard lock(mutex_);
    ++done_;
    failed_ += failed;
    if (bar_) std::fputs("\r\033[K", stderr);
    draw();
  }
  void finish() {
    std::lock_guard lock(mutex_);
    if (bar_) std::fputs("\r\033[K", stderr);
    bar_ = false;  // messages after the batch are plain lines
  }

 private:
  void draw() {
    if (!bar_) return;
    const int width = 30, filled = int(width * done_ / std::max<std::size_t>(total_, 1));
    std::fprintf(stderr, "[%s%s] %zu/%zu files%s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done_, total_,
                 failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "");
    std::fflush(stderr);
  }
  std::mutex mutex_;
  bool quiet_, bar_;
  std::size_t total_, done_ = 0, failed_ = 0;
};

Record convert_one(const BatchOptions& o, const Job& job, Console& console) {
  Record r;
  const auto start = std::chrono::steady_clock::now();
  const long long baseline = thread_current();
  reset_thread_peak();
  auto warn = [&](const std::string& w) {
    ++r.warnings;
    console.message("warning: " + w);
  };
  try {
    if (!job.error.empty()) throw Error(job.error);
    ReadOptions read = o.read;
    read.warn = warn;
    Scene scene = read_scene(job.input, read);
    ConvertOptions convert = o.convert;
    convert.warn = warn;
    const ConvertReport report = convert_scene(scene, convert);
    std::filesystem::create_directories(job.output.parent_path().empty()
                                            ? fs::path(".")
                                            : job.output.parent_path());
    WriteOptions write = o.write;
    write.warn = warn;
    write_scene(scene, job.output, write);
    r.status = "ok";
    r.triangles_in = report.triangles_in;
    r.triangles_out = report.triangles_out;
    r.vertices_in = report.vertices_in;
    r.vertices_out = report.vertices_out;
    r.max_deviation = report.max_deviation;
    r.radius = report.radius;
  } catch (const Error& e) {
    r.error = e.what();
  } catch (const std::bad_alloc&) {
    r.error = job.input.string() + ": out of memory";
  } catch (const std::exception& e) {
    r.error = job.input.string() + ": " + e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.peak_memory = thread_peak_since_reset(baseline);
  if (!r.error.empty()) console.message("error: " + r.error, true);
  if (o.verbose && r.status == "ok") {
    char line[512];
    std::snprintf(line, sizeof line, "%s -> %s: %zu -> %zu triangles, R %g, max deviation %s, "
                  "%.3f s, %.1f MB", job.input.string().c_str(), job.output.string().c_str(),
                  r.triangles_in, r.triangles_out, r.radius,
                  r.max_deviation ? std::to_string(*r.max_deviation).c_str() : "-", r.seconds,
                  double(r.peak_memory) / 1e6);
    console.message(line);
  }
  return r;
}

nlohmann::ordered_json to_json(const Job& job, const Record& r) {
  nlohmann::ordered_json j;
  j["input"] = job.input.string();
  j["output"] = job.output.string();
  j["status"] = r.status;
  j["error"] = r.error.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.error);
  j["triangles_in"] = r.triangles_in;
  j["triangles_out"] = r.triangles_out;
  j["vertices_in"] = r.vertices_in;
  j["vertices_out"] = r.vertices_out;
  j["max_deviation"] = r.max_deviation ? nlohmann::ordered_json(*r.max_deviation)
                                       : nlohmann::ordered_json();
  j["seconds"] = r.seconds;
  j["peak_memory"] = r.peak_memory;
  j["warnings"] = r.warnings;
  j["radius"] = r.status == "ok" ? nlohmann::ordered_json(r.radius) : nlohmann::ordered_json();
  return j;
}

}  // namespace

int run_batch(const BatchOptions& o, std::vector<Job> jobs) {
  Console console(o, jobs.size());
  std::vector<Record> records(jobs.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < jobs.size();) {
      records[i] = convert_one(o, jobs[i], console);
      console.done(records[i].status != "ok");
    }
  };
  const unsigned threads = std::max(1u, std::min<unsigned>(o.jobs, unsigned(jobs.size())));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  console.finish();

  std::size_t failed = 0;
  for (const Record& r : records) failed += r.status != "ok";
  int code = failed == 0 ? kOk : failed == records.size() ? kAllFailed : kSomeFailed;
  if (!jobs.empty() && jobs.size() > 1 && !o.quiet)
    console.message(std::to_string(records.size() - failed) + " of " +
                    std::to_string(records.size()) + " files converted");
  if (o.report) {
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < jobs.size(); ++i) files.push_back(to_json(jobs[i], records[i]));
    nlohmann::ordered_json doc;
    doc["files"] = std::move(files);
    doc["ok"] = records.size() - failed;
    doc["failed"] = failed;
    const std::string text = doc.dump(2) + "\n";
    try {
      write_file_atomically(*o.report, std::span(reinterpret_cast<const std::uint8_t*>(text.data()),
                                                 text.size()));
    } catch (const std::exception& e) {
      console.message(std::string("error: cannot write the report: ") + e.what(), true);
      code = kAllFailed;
    }
  }
  return code;
}

}  // namespace curvify::tool
