// curvify_cli_checks: the checks cli_faults_test.sh calls (a program of their own, not
// registered with CTest): whether a file reads completely (CliSupport.FileReads), and whether
// a --report says what it should (CliSupport.ReportCounts). Each needs its variables; run
// without them it fails.
#include <cstdlib>

#include "reliability_support.h"

namespace curvify::reliability {
namespace {

TEST(CliSupport, FileReads) {
  const char* file = std::getenv("CURVIFY_CHECK_FILE");
  ASSERT_NE(file, nullptr) << "set CURVIFY_CHECK_FILE (cli_faults_test.sh does)";
  EXPECT_EQ(read_error(file), "");
}

// CURVIFY_CHECK_REPORT: the report; CURVIFY_EXPECT_OK / _FAILED / _CANCELLED: how many files
// it must list as converted / failed / cancelled (by a signal). Every record that is not "ok"
// must have a one-line error naming its input.
TEST(CliSupport, ReportCounts) {
  const char* file = std::getenv("CURVIFY_CHECK_REPORT");
  ASSERT_NE(file, nullptr) << "set CURVIFY_CHECK_REPORT (cli_faults_test.sh does)";
  const auto bytes = read_bytes(file);
  json report;
  ASSERT_NO_THROW(report = json::parse(bytes.begin(), bytes.end())) << file;
  std::size_t ok = 0, failed = 0, cancelled = 0;
  for (const json& f : report.at("files")) {
    const std::string input = f.at("input");
    if (f.at("status") == "ok") {
      ++ok;
      continue;
    }
    ++(f.at("status") == "cancelled" ? cancelled : failed);
    ASSERT_TRUE(f.at("error").is_string()) << input;
    const std::string error = f.at("error");
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_NE(error.find(fs::path(input).filename().string()), std::string::npos)
        << "the error does not name " << input << ": " << error;
  }
  if (const char* n = std::getenv("CURVIFY_EXPECT_OK"); n && *n) {
    EXPECT_EQ(ok, std::stoul(n));
  }
  if (const char* n = std::getenv("CURVIFY_EXPECT_FAILED"); n && *n) {
    EXPECT_EQ(failed, std::stoul(n));
  }
  if (const char* n = std::getenv("CURVIFY_EXPECT_CANCELLED"); n && *n) {
    EXPECT_EQ(cancelled, std::stoul(n));
  }
  if (report.contains("cancelled")) {
    EXPECT_EQ(report["cancelled"], cancelled);
  }
  if (report.contains("ok")) {
    EXPECT_EQ(report["ok"], ok);
  }
  if (report.contains("failed")) {
    EXPECT_EQ(report["failed"], failed);
  }
}

}  // namespace
}  // namespace curvify::reliability
