#include "batch.h"

#include "curvify/inspect.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "byte_size.h"
#include "memory.h"
#include "stop_signals.h"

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

// The files a job writes: the output, and for .gltf its <stem>.bin; its images are
// <stem>_<digits>.<ext> (the glTF writer's names, docs/io.md), which no other output of the
// run can take (an image extension is never .bin, .gltf or .glb).
bool is_image_of(const fs::path& file, const fs::path& gltf_output) {
  if (file.parent_path() != gltf_output.parent_path()) return false;
  const std::string name = lower(file.filename().string());
  const std::string prefix = lower(gltf_output.stem().string()) + "_";
  if (name.rfind(prefix, 0) != 0) return false;
  std::size_t i = prefix.size();
  const std::size_t digits = i;
  while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
  return i > digits && i < name.size() && name[i] == '.';
}

// Refuses (job.error) every job that would write over a file the run reads: an input, or a
// file an input reads (its .bin, images, .mtl, textures: curvify::referenced_files). Only the
// inputs in a folder that receives an output, or above one, are opened for that.
void refuse_collisions(std::vector<Job>& jobs) {
  std::set<fs::path> output_dirs;
  for (const Job& j : jobs) output_dirs.insert(normal(j.output).parent_path());
  auto near_outputs = [&](const fs::path& dir) {
    for (const fs::path& out : output_dirs) {
      const fs::path rel = out.lexically_relative(dir);
      if (!rel.empty() && *rel.begin() != "..") return true;
    }
    return false;
  };
  std::map<fs::path, fs::path> read;  // file the run reads -> the input that reads it
  for (const Job& j : jobs) read.emplace(normal(j.input), normal(j.input));
  for (const Job& j : jobs) {
    const fs::path input = normal(j.input);
    if (!near_outputs(input.parent_path())) continue;
    for (const fs::path& f : referenced_files(input)) read.emplace(normal(f), input);
  }
  auto collision = [&](const fs::path& written) -> std::string {
    const auto it = read.find(written);
    if (it == read.end()) return {};
    return it->first == it->second
               ? "it is an input"
               : "it is a file that the input " + it->second.string() + " reads";
  };
  for (Job& j : jobs) {
    if (!j.error.empty()) continue;
    const fs::path out = normal(j.output);
    std::vector<fs::path> written = {out};
    const bool gltf = lower(out.extension().string()) == ".gltf";
    if (gltf) written.push_back(out.parent_path() / (out.stem().string() + ".bin"));
    for (const fs::path& w : written)
      if (const std::string why = collision(w); !why.empty()) {
        j.error = j.input.string() + ": refusing to write " + w.string() + ": " + why;
        break;
      }
    if (!j.error.empty() || !gltf) continue;
    for (const auto& [file, input] : read)
      if (is_image_of(file, out)) {
        j.error = j.input.string() + ": refusing to write " + out.string() +
                  ": its images take names like " + file.filename().string() + ", " +
                  collision(file) + "; choose another output name";
        break;
      }
  }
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
        job.error = f.string() + ": its output " + job.output.string() + " is also the output of " +
                    it->second.string() + "; convert it separately";
      jobs.push_back(std::move(job));
    }
  }
  refuse_collisions(jobs);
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
  std::optional<double> placement_error;  // checked on the written file (--draco, --meshopt)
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

// The library's budget errors say which limit they met (Error::limit); the tool names the flag
// that raises it.
std::string budget_advice(const Error& e, const BatchOptions& o) {
  if (e.kind() != ErrorKind::budget) return "";
  switch (e.limit()) {
    case Limit::triangles:
      return "; raise --max-triangles or --tolerance";
    case Limit::memory:
      return "; raise --max-memory or --tolerance";
    case Limit::bytes:
      return " (the --max-memory budget, " + format_byte_size(o.read.max_bytes) +
             "; raise --max-memory to convert this file)";
    case Limit::none:
      break;
  }
  return "";
}

Scene read_input(const BatchOptions& o, const Job& job, const WarningSink& warn) {
  ReadOptions read = o.read;
  read.warn = warn;
  return read_scene(job.input, read);
}

// A compressed file is read back and inspected as a pipeline's gate would: it must pass every
// check of docs/format.md (Draco: the default quantization bits are chosen so that it does;
// --draco-bits may ask for fewer; meshopt is lossless). Returns the largest placement error
// (source units); a file that fails is removed and the job fails, naming the check.
double check_compressed_output(const BatchOptions& o, const Job& job) {
  const Scene back = read_scene(job.output, o.read);
  const InspectReport report = inspect_scene(back);
  double placement = 0;
  for (const InspectCheck& c : report.checks)
    if (c.name == "placement_rule") placement = c.max_error;
  for (const InspectCheck& c : report.checks) {
    if (c.passed) continue;
    std::error_code ignored;
    fs::remove(job.output, ignored);
    char what[160];
    std::snprintf(what, sizeof what, "%s: %g > %g %s at %s", c.name.c_str(), c.max_error, c.limit,
                  c.unit.c_str(), c.worst.c_str());
    if (o.write.meshopt.enabled)
      throw Error(job.input.string() + ": its meshopt-compressed output " + job.output.string() +
                  " fails curvify-inspect (" + what + "; the output is removed)");
    throw Error(job.input.string() + ": its Draco-compressed output " + job.output.string() +
                " fails curvify-inspect (" + what +
                "): the quantization is too coarse; raise "
                "--draco-bits (the output is removed)");
  }
  return placement;
}

// CURVIFY_TEST_DELAY_MS: for the signal tests only (cli_faults_test.sh), each file waits this
// long between converting and writing, so that a signal certainly finds a file in progress.
unsigned test_delay_ms() {
  const char* text = std::getenv("CURVIFY_TEST_DELAY_MS");
  return text ? unsigned(std::strtoul(text, nullptr, 10)) : 0;
}

Record convert_one(const BatchOptions& o, const Job& job, Console& console, unsigned delay_ms) {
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
    Scene scene = read_input(o, job, warn);
    ConvertOptions convert = o.convert;
    convert.warn = warn;
    const ConvertReport report = convert_scene(scene, convert);
    if (delay_ms) {
      // Says when it pauses, so that a test can send its signal while this file is in progress.
      std::fprintf(stderr, "test delay: %u ms before writing %s\n", delay_ms,
                   job.output.string().c_str());
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    }
    std::filesystem::create_directories(
        job.output.parent_path().empty() ? fs::path(".") : job.output.parent_path());
    WriteOptions write = o.write;
    write.warn = warn;
    write_scene(scene, job.output, write);
    if (write.draco.enabled || write.meshopt.enabled)
      r.placement_error = check_compressed_output(o, job);
    r.status = "ok";
    r.triangles_in = report.triangles_in;
    r.triangles_out = report.triangles_out;
    r.vertices_in = report.vertices_in;
    r.vertices_out = report.vertices_out;
    r.max_deviation = report.max_deviation;
    r.radius = report.radius;
  } catch (const Error& e) {
    // Every error line names the file (library messages do; a message from deeper down, e.g.
    // about an output path or an internal limit, is prefixed rather than left anonymous).
    r.error = e.what() + budget_advice(e, o);
    const std::string input = job.input.string();
    auto names = [&](const std::filesystem::path& p) {
      return r.error.rfind(p.string(), 0) == 0 || r.error.rfind(p.filename().string(), 0) == 0;
    };
    if (!names(job.input) && !names(job.output)) r.error = input + ": " + r.error;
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
    char placement[64] = "";
    if (r.placement_error)
      std::snprintf(placement, sizeof placement, ", placement error %.3g", *r.placement_error);
    std::snprintf(line, sizeof line,
                  "%s -> %s: %zu -> %zu triangles, R %g, max deviation %s%s, "
                  "%.3f s, %.1f MB",
                  job.input.string().c_str(), job.output.string().c_str(), r.triangles_in,
                  r.triangles_out, r.radius,
                  r.max_deviation ? std::to_string(*r.max_deviation).c_str() : "-", placement,
                  r.seconds, double(r.peak_memory) / 1e6);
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
  j["max_deviation"] =
      r.max_deviation ? nlohmann::ordered_json(*r.max_deviation) : nlohmann::ordered_json();
  j["placement_error"] =
      r.placement_error ? nlohmann::ordered_json(*r.placement_error) : nlohmann::ordered_json();
  j["seconds"] = r.seconds;
  j["peak_memory"] = r.peak_memory;
  j["warnings"] = r.warnings;
  j["radius"] = r.status == "ok" ? nlohmann::ordered_json(r.radius) : nlohmann::ordered_json();
  return j;
}

enum class JobState { waiting, running, done };

// What the workers, the main thread and the signal watcher share.
struct Batch {
  Batch(const BatchOptions& options, const std::vector<Job>& job_list)
      : o(options),
        jobs(job_list),
        console(options, job_list.size()),
        records(job_list.size()),
        state(job_list.size(), JobState::waiting) {}

  const BatchOptions& o;
  const std::vector<Job>& jobs;
  Console console;
  std::atomic<int> stop_signal{0};  // the first stop signal; no job starts after it
  std::mutex mutex;                 // guards the rest
  std::vector<Record> records;
  std::vector<JobState> state;
  bool report_written = false;

  // Records of the jobs that did not finish say why (with the lock held).
  void mark_unfinished(int signo) {
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (state[i] == JobState::done) continue;
      records[i] = Record{};
      records[i].status = "cancelled";
      const char* why = state[i] == JobState::running ? ": interrupted while converting ("
                                                      : ": not started (the batch was stopped by ";
      records[i].error = jobs[i].input.string() + why + stop_signal_name(signo) + ")";
    }
  }

  // Writes --report (with the lock held); false when it could not be written.
  bool write_report() {
    report_written = true;
    if (!o.report) return true;
    std::size_t ok = 0, failed = 0, cancelled = 0;
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      files.push_back(to_json(jobs[i], records[i]));
      const std::string& s = records[i].status;
      (s == "ok" ? ok : s == "cancelled" ? cancelled : failed) += 1;
    }
    nlohmann::ordered_json doc;
    doc["files"] = std::move(files);
    doc["ok"] = ok;
    doc["failed"] = failed;
    doc["cancelled"] = cancelled;
    const int signo = stop_signal;
    doc["interrupted"] =
        signo ? nlohmann::ordered_json(stop_signal_name(signo)) : nlohmann::ordered_json();
    const std::string text = doc.dump(2) + "\n";
    try {
      write_file_atomically(
          *o.report, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
      return true;
    } catch (const std::exception& e) {
      console.message(std::string("error: cannot write the report: ") + e.what(), true);
      return false;
    }
  }

  std::size_t count(JobState s) const {
    return std::size_t(std::count(state.begin(), state.end(), s));
  }
};

// The first signal: no new file starts, the running ones finish.
void stop_after_running(Batch& b, int signo) {
  b.stop_signal = signo;
  std::size_t running;
  {
    std::lock_guard lock(b.mutex);
    running = b.count(JobState::running);
  }
  const std::string name = stop_signal_name(signo);
  b.console.message(name + ": stopping after the " + std::to_string(running) + " file" +
                        (running == 1 ? "" : "s") + " in progress (" + name +
                        " again stops at once, without them)",
                    true);
}

// A later signal: the report now, the files in progress are dropped (their targets keep the
// old contents), the temporary files of their writes removed, the process ends.
[[noreturn]] void stop_now(Batch& b, int signo) {
  const int first = b.stop_signal ? int(b.stop_signal) : signo;
  std::lock_guard lock(b.mutex);  // workers wait here; nothing is recorded after this
  std::size_t running = 0;
  if (!b.report_written) {
    running = b.count(JobState::running);
    b.mark_unfinished(first);
    b.write_report();
  }
  b.console.finish();
  b.console.message(std::string(stop_signal_name(signo)) + " again: stopped at once, " +
                        std::to_string(running) + " file" + (running == 1 ? "" : "s") +
                        " in progress not written",
                    true);
  exit_removing_temporary_files(kSignalBase + first);
}

}  // namespace

int run_batch(const BatchOptions& o, std::vector<Job> jobs) {
  Batch b(o, jobs);
  StopWatcher watcher([&b](int signo) { stop_after_running(b, signo); },
                      [&b](int signo) { stop_now(b, signo); });
  const unsigned delay_ms = test_delay_ms();
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    while (!b.stop_signal) {
      const std::size_t i = next++;
      if (i >= jobs.size()) break;
      {
        std::lock_guard lock(b.mutex);
        if (b.stop_signal) break;  // set while this worker took the index
        b.state[i] = JobState::running;
      }
      Record r = convert_one(o, jobs[i], b.console, delay_ms);
      const bool failed = r.status != "ok";
      {
        std::lock_guard lock(b.mutex);
        b.records[i] = std::move(r);
        b.state[i] = JobState::done;
      }
      b.console.done(failed);
    }
  };
  const unsigned threads = std::max(1u, std::min<unsigned>(o.jobs, unsigned(jobs.size())));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  b.console.finish();

  std::lock_guard lock(b.mutex);
  const int signo = b.stop_signal;
  std::size_t ok = 0, failed = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (b.state[i] == JobState::done) (b.records[i].status == "ok" ? ok : failed) += 1;
  int code = failed == 0 ? kOk : ok == 0 ? kAllFailed : kSomeFailed;
  if (signo) {
    b.mark_unfinished(signo);
    code = kSignalBase + signo;
    b.console.message(std::string("interrupted by ") + stop_signal_name(signo) + ": " +
                          std::to_string(ok) + " of " + std::to_string(jobs.size()) +
                          " files converted, " + std::to_string(failed) + " failed, " +
                          std::to_string(jobs.size() - ok - failed) + " not started",
                      true);
  } else if (jobs.size() > 1 && !o.quiet) {
    b.console.message(std::to_string(ok) + " of " + std::to_string(jobs.size()) +
                      " files converted");
  }
  if (!b.write_report() && !signo) code = kOutput;
  return code;
}

}  // namespace curvify::tool
