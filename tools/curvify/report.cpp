#include "report.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "stop_signals.h"

namespace curvify::tool {

Console::Console(const BatchOptions& o, std::size_t total)
    : quiet_(o.quiet), bar_(!o.quiet && total > 1 && isatty(STDERR_FILENO)), total_(total) {}

void Console::message(const std::string& line, bool is_error) {
  if (quiet_ && !is_error) return;
  std::lock_guard lock(mutex_);
  if (bar_) std::fputs("\r\033[K", stderr);
  std::fprintf(stderr, "curvify: %s\n", line.c_str());
  draw();
}

void Console::done(bool failed) {
  std::lock_guard lock(mutex_);
  ++done_;
  failed_ += failed;
  if (bar_) std::fputs("\r\033[K", stderr);
  draw();
}

void Console::finish() {
  std::lock_guard lock(mutex_);
  if (bar_) std::fputs("\r\033[K", stderr);
  bar_ = false;
}

void Console::draw() {
  if (!bar_) return;
  const int width = 30, filled = int(width * done_ / std::max<std::size_t>(total_, 1));
  std::fprintf(stderr, "[%s%s] %zu/%zu files%s", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done_, total_,
               failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "");
  std::fflush(stderr);
}

namespace {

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
  if (r.worst_pose_deviation)
    j["worst_pose"] = {{"pose", r.worst_pose}, {"deviation", *r.worst_pose_deviation}};
  else
    j["worst_pose"] = nullptr;
  j["placement_error"] =
      r.placement_error ? nlohmann::ordered_json(*r.placement_error) : nlohmann::ordered_json();
  j["seconds"] = r.seconds;
  j["peak_memory"] = r.peak_memory;
  j["warnings"] = r.warnings;
  j["radius"] = r.status == "ok" ? nlohmann::ordered_json(r.radius) : nlohmann::ordered_json();
  return j;
}
}  // namespace

std::string report_text(const std::vector<Job>& jobs, const std::vector<Record>& records,
                        int stop_signal) {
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
  doc["interrupted"] = stop_signal ? nlohmann::ordered_json(stop_signal_name(stop_signal))
                                   : nlohmann::ordered_json();
  return doc.dump(2) + "\n";
}

}  // namespace curvify::tool
