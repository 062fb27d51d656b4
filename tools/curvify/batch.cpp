// The curvify tool's batch runner (batch.h): each job read, converted, written (and, compressed,
// read back and inspected) on a pool of threads; stop signals; the report written at the end.
#include "batch.h"

#include "curvify/inspect.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "byte_size.h"
#include "curvify/parallel.h"
#include "memory.h"
#include "report.h"
#include "stop_signals.h"

namespace curvify::tool {

namespace fs = std::filesystem;

namespace {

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
    r.worst_pose_deviation = report.worst_pose_deviation;
    r.worst_pose = report.worst_pose;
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
    const std::string text = report_text(jobs, records, stop_signal);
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

int run_batch(const BatchOptions& requested, std::vector<Job> jobs) {
  const unsigned threads = std::max(1u, std::min<unsigned>(requested.jobs, unsigned(jobs.size())));
  BatchOptions o = requested;
  o.convert.threads =
      requested.threads ? requested.threads : std::max(1u, resolve_threads(0) / threads);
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
