// Shared by the libFuzzer targets: a private folder per process for the input files (the
// readers take paths, and URIs resolve inside the input's folder, so in/ holds nothing but
// the input and every run is reproducible), the fuzzers' limits, and the contract check.
//
// The contract the fuzzers enforce: a read or a conversion either succeeds or throws
// curvify::Error whose message is one line. Any other exception, a crash, a sanitizer report,
// a leak, a timeout or an RSS over the limit is a finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "curvify/io.h"

namespace curvify::fuzz {

namespace fs = std::filesystem;

// Decoded data allowed per input. Inputs are at most a few 100 KB (-max_len), so this only
// bounds what a tiny file may ask for (accessors without buffer views, Draco point counts).
inline constexpr std::uint64_t kMaxBytes = std::uint64_t(32) << 20;

// $CURVIFY_FUZZ_TMP/curvify-fuzz-PID/{in,out}, by default under /dev/shm (or TMPDIR when
// /dev/shm is absent); removed at a normal exit (scripts/fuzz.sh removes what crashes leave).
class Workspace {
 public:
  static Workspace& get() {
    static Workspace w;
    return w;
  }
  const fs::path& in() const { return in_; }
  const fs::path& out() const { return out_; }

  // Empties in/ and out/, writes `bytes` as in/NAME and returns its path.
  fs::path put(const std::string& name, std::span<const std::uint8_t> bytes) {
    clear();
    return add(name, bytes);
  }
  // Writes one more file into in/.
  fs::path add(const std::string& name, std::span<const std::uint8_t> bytes) {
    const fs::path file = in_ / name;
    std::ofstream f(file, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!f) {
      std::fprintf(stderr, "fuzz: cannot write %s\n", file.c_str());
      std::abort();
    }
    return file;
  }
  void clear() {
    for (const fs::path& dir : {in_, out_}) {
      std::error_code ec;
      fs::remove_all(dir, ec);
      fs::create_directories(dir);
    }
  }

 private:
  Workspace() {
    std::error_code ec;
    const char* env = std::getenv("CURVIFY_FUZZ_TMP");
    fs::path base = env && *env                        ? fs::path(env)
                    : fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm")
                                                       : fs::temp_directory_path();
    root_ = base / ("curvify-fuzz-" + std::to_string(::getpid()));
    in_ = root_ / "in";
    out_ = root_ / "out";
    clear();
    std::atexit([] {
      std::error_code e;
      fs::remove_all(get().root_, e);
    });
  }
  fs::path root_, in_, out_;
};

inline std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

inline ReadOptions read_options() {
  ReadOptions o;
  o.max_bytes = kMaxBytes;
  return o;
}

// In the fuzzers a finding aborts (libFuzzer saves the input); compiled into the regression
// tests (CURVIFY_FUZZ_IN_TESTS, tests/reliability/) it throws Finding for the test to report.
struct Finding : std::logic_error {
  using std::logic_error::logic_error;
};

[[noreturn]] inline void finding(const std::string& what) {
#ifdef CURVIFY_FUZZ_IN_TESTS
  throw Finding(what);
#else
  std::fprintf(stderr, "curvify fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
#endif
}

// Each fuzzer defines one `int NAME(const std::uint8_t*, std::size_t)` in curvify::fuzz and
// names it here: that is libFuzzer's entry point, except in the regression tests, which
// call all six.
#ifdef CURVIFY_FUZZ_IN_TESTS
#define CURVIFY_FUZZ_ENTRY(function)
#else
#define CURVIFY_FUZZ_ENTRY(function)                                                  \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return curvify::fuzz::function(data, size);                                       \
  }
#endif

// Runs f(); an Error must be one line that starts with the input's name (its path, or for
// OBJ and MTL messages "in.obj: line 3: ..." its file name); anything but an Error is a
// finding. Returns whether f() completed.
template <typename F>
bool run_checked(F&& f) {
  try {
    f();
    return true;
  } catch (const Error& e) {
    const std::string_view message = e.what();
    if (message.empty() || message.find('\n') != std::string_view::npos)
      finding("an Error message that is not one line: '" + std::string(message) + "'");
    const std::string folder = Workspace::get().in().string() + "/in.";
    if (message.rfind(folder, 0) != 0 && message.rfind("in.", 0) != 0)
      finding("an Error message that does not start with the file's name: '" +
              std::string(message) + "'");
    return false;
  } catch (const std::exception& e) {
    finding(std::string("an exception that is not curvify::Error escaped: ") + e.what());
  } catch (...) {
    finding("an exception that is not std::exception escaped");
  }
}

// The writers' output must read back: write `scene` as out/NAME, read it again.
inline void check_round_trip(const Scene& scene, const std::string& name,
                             const WriteOptions& options = {}) {
  const fs::path file = Workspace::get().out() / name;
  try {
    write_scene(scene, file, options);
  } catch (const Error&) {
    return;  // a scene the writer refuses with an Error is fine; the check is on reading
  } catch (const std::exception& e) {
    finding(std::string("write_scene threw a non-Error exception: ") + e.what());
  }
  try {
    read_scene(file);  // default limits: what was written may be larger than the input
  } catch (const std::exception& e) {
    finding(std::string("what write_scene wrote does not read back: ") + e.what());
  }
}

// fuzz/meshopt_fuzzer.cpp: a .glb of one indexed triangle primitive whose POSITION and index
// views are EXT_meshopt_compression views of the given data (the uncompressed views in a
// fallback buffer without data); `selector` picks the layout as the fuzzer's first byte does.
// tests/reliability/hostile_meshopt_test.cpp builds its files with it too.
struct MeshoptInput {
  unsigned selector = 0;
  std::size_t vertices = 0, triangles = 0;  // as declared (0 counts as 1)
  std::vector<std::uint8_t> vertex_data, index_data;
};
std::vector<std::uint8_t> meshopt_glb(const MeshoptInput& in);

}  // namespace curvify::fuzz
