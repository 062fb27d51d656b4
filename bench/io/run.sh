#!/usr/bin/env bash
# The I/O benchmark: generates a 1M-vertex, 2M-triangle GLB (POSITION, NORMAL, TEXCOORD_0)
# and times curvify's read+write against `gltf-transform copy` on the same file, side by
# side, with wall time and peak resident memory from /usr/bin/time.
#
#   bench/io/run.sh [BUILD_DIR]     default BUILD_DIR: build
#
# gltf-transform (npm @gltf-transform/cli) is installed into $CURVIFY_CACHE (default
# <repo>/.cache/npm). Each tool runs RUNS times (default 3); the best run is reported.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$repo/build}
cache=${CURVIFY_CACHE:-$repo/.cache/npm}
runs=${RUNS:-3}
cli_version=4.5.1

cmake --build "$build" --target curvify_bench_make_glb curvify_bench_copy >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if [ ! -f "$cache/node_modules/@gltf-transform/cli/package.json" ]; then
  mkdir -p "$cache"
  echo "installing @gltf-transform/cli@$cli_version into $cache" >&2
  flock "$cache/.lock" npm install --prefix "$cache" --no-audit --no-fund --loglevel=error \
    "@gltf-transform/cli@$cli_version" >&2
fi
gltf_transform=(node "$cache/node_modules/@gltf-transform/cli/bin/cli.js")

"$build/bench/io/curvify_bench_make_glb" "$work/grid.glb"
size=$(stat -c %s "$work/grid.glb")

# best_of LABEL COMMAND...: prints "seconds kilobytes" of the fastest of $runs runs.
best_of() {
  local best_s="" best_kb=""
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
    read -r s kb <"$work/time"
    if [ -z "$best_s" ] || awk "BEGIN{exit !($s < $best_s)}"; then best_s=$s; best_kb=$kb; fi
  done
  echo "$best_s $best_kb"
}

read -r ours_s ours_kb < <(best_of "$build/bench/io/curvify_bench_copy" "$work/grid.glb" "$work/ours.glb")
read -r theirs_s theirs_kb < <(best_of "${gltf_transform[@]}" copy "$work/grid.glb" "$work/theirs.glb")

awk -v size="$size" -v os="$ours_s" -v okb="$ours_kb" -v ts="$theirs_s" -v tkb="$theirs_kb" -v runs="$runs" 'BEGIN {
  mib = size / 1048576
  printf "input: 1,000,000 vertices, 1,996,002 triangles, %.1f MiB (.glb); best of %d runs\n", mib, runs
  printf "%-26s %10s %14s %16s\n", "tool", "wall (s)", "peak RSS (MiB)", "RSS / file size"
  printf "%-26s %10.2f %14.1f %16.2f\n", "curvify read+write", os, okb / 1024, okb * 1024 / size
  printf "%-26s %10.2f %14.1f %16.2f\n", "gltf-transform copy", ts, tkb / 1024, tkb * 1024 / size
  printf "speed-up: %.1fx (goal >= 3x); curvify peak memory %.2fx the file (goal <= 3x)\n", ts / os, okb * 1024 / size
}'
