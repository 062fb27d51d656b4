#!/usr/bin/env bash
# Builds the libFuzzer targets and runs each one for SECONDS (default 60).
#   scripts/fuzz.sh [SECONDS]
# The fuzzers live in build-sanitize/ (clang, ASan+UBSan, the same build as
# scripts/test.sh --sanitize, so after that only fuzz/ is compiled). Seeds: the small files of
# tests/data and the feature scenes of curvify-samples (made at run time by
# curvify_fuzz_seeds), fuzz/corpus/ and every past finding in tests/reliability/inputs/. What the fuzzers learn is kept in
# build-sanitize/fuzz-corpus/ for the next run.
# Exit code 0 when no target found anything; 1 otherwise, with each crashing input saved in
# build-sanitize/fuzz-findings/<target>/ and the command that reproduces it printed.
# Environment: CURVIFY_JOBS (targets run side by side, default 2), CURVIFY_FUZZ_BUILD (build
# folder, default build-sanitize), CURVIFY_FUZZ_SEED (libFuzzer's -seed; unset: a random seed
# each run. CI sets it, so that a CI finding replays with the same seed). docs/reliability.md has the details.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
case "$seconds" in
  '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, not '$seconds'" >&2; exit 1 ;;
esac
build_dir=${CURVIFY_FUZZ_BUILD:-build-sanitize}
jobs=${CURVIFY_JOBS:-2}

bash scripts/setup.sh >/dev/null
cmake_args=($(bash scripts/sanitize-args.sh))
if command -v ccache >/dev/null 2>&1; then
  cmake_args+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build_dir" -G Ninja "${cmake_args[@]}" >/dev/null
cmake --build "$build_dir" -j "$jobs" --target curvify_fuzzers

seeds="$build_dir/fuzz-seeds"
rm -rf "$seeds"
"$build_dir/fuzz/curvify_fuzz_seeds" tests/data "$seeds" 65536

# Each fuzzer writes its inputs under here; removed at the end (crashes leave files behind).
export CURVIFY_FUZZ_TMP
CURVIFY_FUZZ_TMP=$(mktemp -d "${TMPDIR:-/tmp}/curvify-fuzz.XXXXXX")
if [ -d /dev/shm ] && [ -w /dev/shm ]; then
  rmdir "$CURVIFY_FUZZ_TMP"
  CURVIFY_FUZZ_TMP=$(mktemp -d /dev/shm/curvify-fuzz.XXXXXX)
fi
logs=$(mktemp -d "${TMPDIR:-/tmp}/curvify-fuzz-logs.XXXXXX")
trap 'rm -rf "$CURVIFY_FUZZ_TMP" "$logs"' EXIT

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:allocator_may_return_null=1:intercept_tls_get_addr=0
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# target max_len dictionary
targets=(
  "gltf    65536 gltf"
  "glb     65536 gltf"
  "obj     65536 obj"
  "mtl     16384 mtl"
  "draco   65536 -"
  "meshopt 65536 -"
  "convert 16384 gltf"
)

run_one() {
  local target=$1 max_len=$2 dict=$3
  local corpus="$build_dir/fuzz-corpus/$target" findings="$build_dir/fuzz-findings/$target"
  mkdir -p "$corpus" "$findings"
  local args=(-max_total_time="$seconds" -max_len="$max_len" -rss_limit_mb=2048 -timeout=25
              -print_final_stats=1 -artifact_prefix="$findings/")
  [ "$dict" != - ] && args+=(-dict="fuzz/$dict.dict")
  [ -n "${CURVIFY_FUZZ_SEED:-}" ] && args+=(-seed="$CURVIFY_FUZZ_SEED")
  local dirs=("$corpus")
  for d in "$seeds/$target" "fuzz/corpus/$target" "tests/reliability/inputs/$target"; do
    [ -d "$d" ] && dirs+=("$d")
  done
  local start=$SECONDS rc=0
  "$build_dir/fuzz/curvify_fuzz_$target" "${args[@]}" "${dirs[@]}" >"$logs/$target.log" 2>&1 || rc=$?
  local runs
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$logs/$target.log" | tail -1)
  if [ "$rc" -eq 0 ]; then
    printf 'fuzz.sh: %-8s ok      %4d s, %8s inputs\n' "$target" $((SECONDS - start)) "${runs:-?}"
  else
    printf 'fuzz.sh: %-8s FAILED  %4d s, %8s inputs (exit %d)\n' "$target" $((SECONDS - start)) "${runs:-?}" "$rc"
    grep -E 'ERROR|SUMMARY|finding|Test unit written' "$logs/$target.log" | head -20 | sed 's/^/    /'
    local unit
    unit=$(sed -n "s/.*Test unit written to //p" "$logs/$target.log" | tail -1)
    [ -n "$unit" ] && echo "    reproduce: $build_dir/fuzz/curvify_fuzz_$target $unit"
  fi
  echo "$rc" >"$logs/$target.rc"
}

echo "fuzz.sh: ${#targets[@]} targets, $seconds s each, $jobs at a time, seed ${CURVIFY_FUZZ_SEED:-random}"
for entry in "${targets[@]}"; do
  read -r target max_len dict <<<"$entry"
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_one "$target" "$max_len" "$dict" &
done
wait
failed=0
for entry in "${targets[@]}"; do
  read -r target _ <<<"$entry"
  [ "$(cat "$logs/$target.rc" 2>/dev/null || echo 1)" = 0 ] || failed=1
done
if [ "$failed" -ne 0 ]; then
  echo "fuzz.sh: findings; each input is a regression test to add (docs/reliability.md)" >&2
  exit 1
fi
echo "fuzz.sh: no findings"
