// The curvify tool's batch runner: expands inputs into jobs (folder mirroring, sharding),
// converts them on a pool of threads, prints progress and messages, writes the report.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "curvify/convert.h"
#include "curvify/io.h"

namespace curvify::tool {

// The exit codes of docs/exit-codes.md (one scheme for every curvify tool). After SIGINT,
// SIGTERM or SIGHUP the tool exits with 128 + the signal's number (130, 143, 129), as shells
// report a process that a signal ended.
enum ExitCode {
  kOk = 0,
  kUsage = 1,
  kSomeFailed = 2,
  kAllFailed = 3,
  kOutput = 4,
  kSignalBase = 128
};

struct BatchOptions {
  std::vector<std::filesystem::path> inputs;  // files and folders, as given
  std::filesystem::path output;
  std::optional<std::string> format;  // "glb" or "gltf"
  ConvertOptions convert;  // convert.max_memory and read.max_bytes: the --max-memory budget
  ReadOptions read;
  WriteOptions write;
  unsigned jobs = 1;
  // Threads of each file's conversion (ConvertOptions::threads); 0: the cores shared among the
  // files converted at once, max(1, cores / min(jobs, files)), so the two do not oversubscribe.
  unsigned threads = 0;
  unsigned shard_index = 0, shard_count = 1;  // 0-based index
  std::optional<std::filesystem::path> report;
  bool quiet = false, verbose = false;
};

// One input file and where its output goes.
struct Job {
  std::filesystem::path input, output;
  std::string error;  // set when the job is refused before it runs (collision, overwrite)
};

// Expands folders (recursively: .gltf, .glb, .obj, sorted), maps outputs (one file, or a
// folder mirroring relative paths), applies the shard. Throws UsageError for bad combinations.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
std::vector<Job> plan_jobs(const BatchOptions& options);

// Runs the jobs and returns the exit code. SIGINT/SIGTERM/SIGHUP (block_stop_signals() must have
// run before any thread was created): the first starts no new job, lets the running ones finish,
// writes the report (the rest "cancelled") and returns 128 + the signal; the second writes the
// report, removes the temporary files of the writes in progress and ends the process at once.
int run_batch(const BatchOptions& options, std::vector<Job> jobs);

}  // namespace curvify::tool
