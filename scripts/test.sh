#!/usr/bin/env bash
# Installs what is needed, builds curvify and runs the whole test suite.
#   scripts/test.sh              RelWithDebInfo build in build/
#   scripts/test.sh --sanitize   ASan+UBSan build in build-sanitize/ (clang; the same build
#                                also holds the fuzzers, see scripts/fuzz.sh)
#   scripts/test.sh --label L    only the tests labelled L (e.g. shared_assets, web)
# Exit code: the tests' result.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build
cmake_args=()
ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) build_dir=build-sanitize; cmake_args+=($(bash scripts/sanitize-args.sh)) ;;
    --label)
      [ $# -ge 2 ] || { echo "test.sh: --label needs a label" >&2; exit 1; }
      ctest_args+=(-L "$2"); shift ;;
    *) echo "test.sh: unknown option '$1' (use --sanitize or --label L)" >&2; exit 1 ;;
  esac
  shift
done

bash scripts/setup.sh

# Two jobs at most: CGAL translation units take ~1.4 GB of memory each.
jobs=${CURVIFY_JOBS:-2}
# ccache makes repeated runs on the same machine cheap; a first run costs nothing extra.
if command -v ccache >/dev/null 2>&1; then
  cmake_args+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
# Explicit, because scripts/demo.sh configures the same build/ folder without tests. The
# sanitizer build leaves the benchmarks out (sanitize-args.sh): timing them there means nothing.
cmake_args+=(-DCURVIFY_BUILD_TESTS=ON -DCURVIFY_BUILD_VIEWER=ON)
[ "$build_dir" = build ] && cmake_args+=(-DCURVIFY_BUILD_BENCH=ON)
cmake -S . -B "$build_dir" -G Ninja "${cmake_args[@]}"
cmake --build "$build_dir" -j "$jobs"

if [ "$build_dir" = build-sanitize ]; then
  # intercept_tls_get_addr=0: clang 14's __tls_get_addr interceptor takes a dynamic TLS block
  # that happens to start 16 bytes into a page for a pre-2.25 glibc header and reads the two
  # words before it, so LeakSanitizer's tracer crashes ("Tracer caught signal 11") in whichever
  # process lays out its memory that way (docs/reliability.md, "Sanitizers").
  # That leaves dynamic TLS unscanned; scripts/lsan.supp names the one library that keeps memory
  # only there.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:intercept_tls_get_addr=0
  export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # The window tests (xvfb-run) preload Mesa's GLX driver so that it stays loaded until the
  # leak check: libGL unloads it at exit, and what its globals point to would read as leaked
  # (tests/render/cli_test.cpp) rather than be suppressed.
  for driver in /usr/lib/*/dri/swrast_dri.so; do
    if [ -f "$driver" ]; then export CURVIFY_SANITIZER_PRELOAD=$driver; fi
  done
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" \
  ${ctest_args[@]+"${ctest_args[@]}"}
