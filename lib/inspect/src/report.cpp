// Text and JSON forms of an inspection report.
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "curvify/inspect.h"

namespace curvify {
namespace {

// JSON has no infinity or NaN: such values are written as null.
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

std::string format_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

}  // namespace

std::string report_to_json(const InspectReport& r) {
  nlohmann::ordered_json j;
  j["file"] = r.file;
  j["passed"] = r.passed();
  j["geometry"] = std::string(geometry_name(r.geometry));
  j["radius"] = r.radius;
  j["placement"] = r.placement;
  j["mapping"] = r.mapping;
  j["version"] = r.version;
  j["tolerance"] =
      r.tolerance >= 0 ? nlohmann::ordered_json(r.tolerance) : nlohmann::ordered_json();
  j["counts"] = r.counts;
  j["extensions_used"] = r.extensions_used;
  auto& checks = j["checks"] = nlohmann::ordered_json::array();
  for (const auto& c : r.checks) {
    checks.push_back({{"name", c.name},
                      {"passed", c.passed},
                      {"checked", c.checked},
                      {"failures", c.failures},
                      {"max_error", number(c.max_error)},
                      {"limit", number(c.limit)},
                      {"unit", c.unit},
                      {"worst", c.worst},
                      {"description", c.description}});
  }
  const auto& d = r.distortion;
  j["distortion"] = {{"triangles", d.triangles},
                     {"edges", d.edges},
                     {"max_deviation", number(d.max_deviation)},
                     {"mean_deviation", number(d.mean_deviation)},
                     {"min_length_ratio", number(d.min_length_ratio)},
                     {"max_length_ratio", number(d.max_length_ratio)},
                     {"mean_length_ratio", number(d.mean_length_ratio)},
                     {"max_angle_change_degrees", number(d.max_angle_change)},
                     {"mean_angle_change_degrees", number(d.mean_angle_change)}};
  return j.dump();
}

std::string report_to_text(const InspectReport& r) {
  std::string out = r.file + ": " + std::string(geometry_name(r.geometry)) + ", radius " +
                    format_number(r.radius) + ", placement " + r.placement + ", mapping " +
                    r.mapping + ", version " + std::to_string(r.version) + ", tolerance " +
                    (r.tolerance >= 0 ? format_number(r.tolerance) : std::string("none")) +
                    "\n  counts:";
  for (const auto& [name, count] : r.counts) out += " " + name + " " + std::to_string(count);
  out += "\n  extensions used:";
  for (const auto& e : r.extensions_used) out += " " + e;
  out += "\n";
  for (const auto& c : r.checks) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-4s %-22s %9zu checked  max error %-9s (limit %s%s%s)",
                  c.passed ? "ok" : "FAIL", c.name.c_str(), c.checked,
                  format_number(c.max_error).c_str(), format_number(c.limit).c_str(),
                  c.unit.empty() ? "" : " ", c.unit.c_str());
    out += line;
    if (!c.passed) out += "  " + std::to_string(c.failures) + " failing, worst at " + c.worst;
    out += "\n";
  }
  const auto& d = r.distortion;
  out += "  distortion: deviation max " + format_number(d.max_deviation) + " mean " +
         format_number(d.mean_deviation) + " (source units); edge length curved/flat min " +
         format_number(d.min_length_ratio) + " mean " + format_number(d.mean_length_ratio) +
         " max " + format_number(d.max_length_ratio) + "; corner angle change max " +
         format_number(d.max_angle_change) + " mean " + format_number(d.mean_angle_change) +
         " degrees\n";
  out += std::string("  result: ") + (r.passed() ? "all checks passed" : "CHECKS FAILED") + "\n";
  return out;
}

}  // namespace curvify
