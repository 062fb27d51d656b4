// Every link in README.md and docs/ (and the READMEs of samples/ and tests/data/) resolves
// inside the repository: a relative target is a file or folder of the checkout, never a path
// above it (a bare clone has nothing beside it), and a #fragment names a heading of its
// Markdown target. Web links (http, https, mailto) are left alone. Source comments that cite
// a document under docs/ name one that exists, and the scripts have their run bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>
#include "test_paths.h"

namespace curvify::test {
namespace {

namespace fs = std::filesystem;

const fs::path kRepo = fs::weakly_canonical(CURVIFY_SOURCE_DIR);

std::string text_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> documents() {
  std::vector<fs::path> docs = {kRepo / "README.md", kRepo / "samples" / "README.md",
                                kRepo / "tests" / "data" / "README.md"};
  for (const auto& e : fs::recursive_directory_iterator(kRepo / "docs"))
    if (e.is_regular_file() && e.path().extension() == ".md") docs.push_back(e.path());
  std::sort(docs.begin(), docs.end());
  return docs;
}

// Markdown without its fenced code blocks and inline code spans (links there are examples).
std::string without_code(const std::string& text) {
  std::string out;
  bool fenced = false;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
    } else if (!fenced) {
      out += std::regex_replace(line, std::regex("`[^`]*`"), "``");
    }
    out += '\n';
    start = end + 1;
  }
  return out;
}

// GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens.
std::string anchor_of(const std::string& heading) {
  std::string a;
  for (const char ch : heading) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c >= 0x80 || ch == '-' || ch == '_') {
      a.push_back(char(std::tolower(c)));
    } else if (ch == ' ') {
      a.push_back('-');
    }
  }
  return a;
}

std::set<std::string> anchors_of(const fs::path& markdown) {
  std::set<std::string> anchors;
  const std::string text = without_code(text_of(markdown));
  static const std::regex heading(R"(^#+ +(.*?) *#*$)");
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::smatch m;
    const std::string line = text.substr(start, end - start);
    if (std::regex_match(line, m, heading)) anchors.insert(anchor_of(m[1].str()));
    start = end + 1;
  }
  return anchors;
}

bool inside_repository(const fs::path& p) {
  const fs::path rel = fs::weakly_canonical(p).lexically_relative(kRepo);
  return !rel.empty() && *rel.begin() != "..";
}

TEST(DocLinks, EveryLinkResolvesInsideTheRepository) {
  // [text](target) and ![alt](target), also across a line break inside the text.
  static const std::regex link(R"(\]\(([^()\s]+)(?:\s+"[^"]*")?\))");
  std::size_t links = 0;
  for (const fs::path& doc : documents()) {
    ASSERT_TRUE(fs::is_regular_file(doc)) << doc;
    const std::string text = without_code(text_of(doc));
    const std::string name = doc.lexically_relative(kRepo).string();
    for (std::sregex_iterator it(text.begin(), text.end(), link), end; it != end; ++it) {
      const std::string target = (*it)[1].str();
      if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 ||
          target.rfind("mailto:", 0) == 0)
        continue;
      ++links;
      const std::size_t hash = target.find('#');
      const std::string path = target.substr(0, hash);
      const std::string fragment = hash == std::string::npos ? "" : target.substr(hash + 1);
      const fs::path resolved = path.empty() ? doc : (doc.parent_path() / path).lexically_normal();
      EXPECT_TRUE(inside_repository(resolved))
          << name << ": " << target << " leaves the repository";
      EXPECT_TRUE(fs::exists(resolved)) << name << ": " << target << " does not exist";
      if (!fragment.empty() && resolved.extension() == ".md" && fs::exists(resolved)) {
        EXPECT_TRUE(anchors_of(resolved).count(fragment))
            << name << ": " << target << ": no heading #" << fragment << " in " << path;
      }
    }
  }
  EXPECT_GT(links, 50u) << "the link pattern finds too few links; is it still right?";
}

// A "docs/<name>.md" cited in a comment or a document names a file that exists.
TEST(DocLinks, CitedDocumentsExist) {
  static const std::regex cited(R"(docs/([A-Za-z0-9_-]+\.md))");
  std::set<std::string> missing;
  std::size_t citations = 0;
  for (const char* top : {"lib", "tools", "tests", "fuzz", "bench", "scripts", "docs", "cmake"}) {
    for (const auto& e : fs::recursive_directory_iterator(kRepo / top)) {
      if (!e.is_regular_file()) continue;
      const std::string ext = e.path().extension().string();
      if (ext != ".cpp" && ext != ".h" && ext != ".md" && ext != ".sh" && ext != ".txt" &&
          ext != ".cmake" && ext != ".py" && ext != ".mjs")
        continue;
      const std::string text = text_of(e.path());
      for (std::sregex_iterator it(text.begin(), text.end(), cited), end; it != end; ++it) {
        ++citations;
        if (!fs::exists(kRepo / "docs" / (*it)[1].str()))
          missing.insert(e.path().lexically_relative(kRepo).string() + ": docs/" + (*it)[1].str());
      }
    }
  }
  for (const std::string& m : missing) ADD_FAILURE() << m << " does not exist";
  EXPECT_GT(citations, 20u);
}

// The README and the docs name scripts/*.sh as commands to run: each has its run bit.
TEST(Scripts, AreExecutable) {
  std::size_t scripts = 0;
  for (const auto& e : fs::directory_iterator(kRepo / "scripts")) {
    if (e.path().extension() != ".sh") continue;
    ++scripts;
    const auto perms = fs::status(e.path()).permissions();
    EXPECT_NE(perms & fs::perms::owner_exec, fs::perms::none)
        << e.path().filename() << " has no run bit";
  }
  EXPECT_GT(scripts, 5u);
}

}  // namespace
}  // namespace curvify::test
