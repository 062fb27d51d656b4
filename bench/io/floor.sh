#!/usr/bin/env bash
# The I/O floor of `--refine none` (docs/benchmarks.md): curvify on the 1000 x 1000-cell grid GLB
# (curvify_bench_make_glb: 1M vertices, 2M triangles, POSITION + NORMAL + TEXCOORD_0) against
# what the file system alone needs in the same run, a read of the input (cat) and a write of as
# many bytes as curvify wrote, with fsync (dd conv=fsync), plus `gltf-transform copy` when it is
# installed (bench/io/run.sh installs it). The commands alternate, RUNS rounds (default 5); each
# one's best wall time is reported, and the ratios of the bests.
#
#   bench/io/floor.sh [BUILD_DIR] [-- CURVIFY OPTIONS...]   default BUILD_DIR: build
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$repo/build}
shift $(($# > 0 ? 1 : 0))
[ "${1:-}" = "--" ] && shift
extra=("$@")
cache=${CURVIFY_CACHE:-$repo/.cache/npm}
runs=${RUNS:-5}

cmake --build "$build" --target curvify curvify_bench_make_glb >/dev/null
curvify=$build/tools/curvify/curvify
work=$(mktemp -d "${TMPDIR:-/tmp}/curvify_floor.XXXXXX")
trap 'rm -rf "$work"' EXIT

"$build/bench/io/curvify_bench_make_glb" "$work/grid.glb" >/dev/null
"$curvify" "$work/grid.glb" -o "$work/out.glb" --refine none -q "${extra[@]}"
in_bytes=$(stat -c %s "$work/grid.glb")
out_bytes=$(stat -c %s "$work/out.glb")

# seconds COMMAND...: wall seconds of one run (from /usr/bin/time), failing loudly.
seconds() {
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$@" >/dev/null 2>"$work/err" || {
    cat "$work/err" >&2
    exit 1
  }
  cat "$work/time"
}
floor() {
  cat "$work/grid.glb" >/dev/null
  dd if=/dev/zero of="$work/floor.bin" bs=4M count="$out_bytes" iflag=count_bytes conv=fsync status=none
}
export -f floor
export work out_bytes
theirs=()
[ -f "$cache/node_modules/@gltf-transform/cli/bin/cli.js" ] &&
  theirs=(node "$cache/node_modules/@gltf-transform/cli/bin/cli.js" copy "$work/grid.glb" "$work/theirs.glb")

declare -A best user sys
keep() {  # keep NAME "WALL USER SYS"
  read -r w u s <<<"$2"
  if [ -z "${best[$1]:-}" ] || awk "BEGIN{exit !($w < ${best[$1]})}"; then
    best[$1]=$w user[$1]=$u sys[$1]=$s
  fi
}
for _ in $(seq "$runs"); do
  keep floor "$(seconds bash -c floor)"
  keep curvify "$(seconds "$curvify" "$work/grid.glb" -o "$work/out.glb" --refine none -q "${extra[@]}")"
  [ ${#theirs[@]} -gt 0 ] && keep theirs "$(seconds "${theirs[@]}")"
done

echo "input $in_bytes bytes, output $out_bytes bytes; best of $runs alternating runs; load $(cut -d' ' -f1-3 /proc/loadavg)"
printf "| what | wall (s) | user (s) | sys (s) | / floor |\n|---|---|---|---|---|\n"
row() { awk -v n="$1" -v w="${best[$2]}" -v u="${user[$2]}" -v s="${sys[$2]}" -v f="${best[floor]}" \
  'BEGIN { printf "| %s | %.3f | %.2f | %.2f | %.2f |\n", n, w, u, s, w / f }'; }
row "floor: cat input, write + fsync output bytes" floor
row "curvify --refine none ${extra[*]}" curvify
[ ${#theirs[@]} -gt 0 ] && row "gltf-transform copy" theirs
awk -v c="${best[curvify]}" -v f="${best[floor]}" 'BEGIN { printf "curvify / floor: %.2f (goal <= 2)\n", c / f }'
if [ ${#theirs[@]} -gt 0 ]; then
  awk -v c="${best[curvify]}" -v t="${best[theirs]}" 'BEGIN { printf "curvify / gltf-transform copy: %.2f (goal <= 0.25)\n", c / t }'
fi
