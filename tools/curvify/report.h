// What a batch tells its user: progress and messages on stderr (Console) and the --report file,
// one record a job (docs/cli.md, "Report").
#pragma once

#include <cstddef>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "batch.h"

namespace curvify::tool {

// What one job did.
struct Record {
  std::string status = "failed", error;
  std::size_t triangles_in = 0, triangles_out = 0, vertices_in = 0, vertices_out = 0;
  std::size_t warnings = 0, peak_memory = 0;
  std::optional<double> max_deviation;
  std::optional<double> worst_pose_deviation;  // ConvertReport::worst_pose_deviation
  std::string worst_pose;
  std::optional<double> placement_error;  // checked on the written file (--draco, --meshopt)
  double seconds = 0, radius = 0;
};

// Messages ("curvify: ..." lines) and, on a terminal with more than one file, a progress bar
// that the messages do not tear. Thread-safe.
class Console {
 public:
  Console(const BatchOptions& o, std::size_t total);
  void message(const std::string& line, bool is_error = false);
  void done(bool failed);  // one more job finished
  void finish();           // the batch is over: the bar goes, later messages are plain lines

 private:
  void draw();
  std::mutex mutex_;
  bool quiet_, bar_;
  std::size_t total_, done_ = 0, failed_ = 0;
};

// The report of jobs[i] -> records[i] as JSON text ({"files": [...], "ok", "failed",
// "cancelled", "interrupted": the stop signal's name or null}).
std::string report_text(const std::vector<Job>& jobs, const std::vector<Record>& records,
                        int stop_signal);

}  // namespace curvify::tool
