#!/usr/bin/env bash
# The conversion benchmarks (docs/benchmarks.md), end to end through the curvify tool:
#   1. quality: adaptive and compact against uniform refinement at the same max deviation, on
#      several scenes (floors far from the origin among them); 1b: elliptic space within its
#      injective radius;
#   2. speed: refinement throughput on one core (Google Benchmark, CPU time, best of RUNS runs);
#   3. `--refine none` on the I/O benchmark's 2M-triangle GLB, side by side with
#      `gltf-transform copy` (best of RUNS runs, wall time and peak RSS);
#   4. memory: peak RSS per output vertex of a conversion that writes about 1M vertices;
#   5. start-up: a tiny file, wall time.
#
#   bench/convert/run.sh [BUILD_DIR]     default BUILD_DIR: build
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$repo/build}
cache=${CURVIFY_CACHE:-$repo/.cache/npm}
runs=${RUNS:-3}
assets=$repo/../shared/assets

cmake --build "$build" --target curvify curvify_bench_refine curvify_bench_scenes \
  curvify_bench_make_glb >/dev/null
curvify=$build/tools/curvify/curvify
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# field FILE KEY: a number from the first record of a --report file.
field() { python3 -c "import json,sys; r=json.load(open('$1'))['files'][0]; print(r['$2'])"; }

echo "== 1. quality: adaptive and compact vs uniform at the same max deviation"
"$build/bench/convert/curvify_bench_scenes" "$work/scenes" >/dev/null
scenes=("$work/scenes/floor_far.glb|--radius 10|0.02" "$work/scenes/floors.glb|--radius 10|0.01"
        "$work/scenes/room.glb|--radius 10|0.002")
if [ -x "$build/tools/curvify-samples/curvify-samples" ] || cmake --build "$build" --target curvify-samples >/dev/null 2>&1; then
  "$build/tools/curvify-samples/curvify-samples" "$work/samples" >/dev/null 2>&1 || true
  for s in lego museum; do
    f=$(ls "$work/samples/$s".gl* 2>/dev/null | head -1 || true)
    [ -n "$f" ] && scenes+=("$f|--radius 10|0.005")
  done
fi
[ -f "$assets/glTF-Sample-Assets/Models/Duck/glTF-Binary/Duck.glb" ] &&
  scenes+=("$assets/glTF-Sample-Assets/Models/Duck/glTF-Binary/Duck.glb|--fit 2|0.002")
[ -f "$assets/obj/common-3d-test-models/data/teapot.obj" ] &&
  scenes+=("$assets/obj/common-3d-test-models/data/teapot.obj|--fit 2|0.0005")
# row FILE GEOMETRY OPTIONS TOLERANCE: one table row, or nothing when uniform exceeds its limit.
row() {
  local file=$1 geometry=$2 opts=$3 tol=$4
  # shellcheck disable=SC2086
  "$curvify" "$file" -o "$work/u.glb" -q -g "$geometry" $opts --refine uniform --tolerance "$tol" --report "$work/u.json" --max-triangles 40000000 || return 0
  local dev tu ta da tc dc
  dev=$(field "$work/u.json" max_deviation)
  # shellcheck disable=SC2086
  "$curvify" "$file" -o "$work/a.glb" -q -g "$geometry" $opts --refine adaptive --tolerance "$dev" --report "$work/a.json"
  # shellcheck disable=SC2086
  "$curvify" "$file" -o "$work/c.glb" -q -g "$geometry" $opts --refine compact --tolerance "$dev" --report "$work/c.json"
  tu=$(field "$work/u.json" triangles_out); ta=$(field "$work/a.json" triangles_out)
  da=$(field "$work/a.json" max_deviation)
  tc=$(field "$work/c.json" triangles_out); dc=$(field "$work/c.json" max_deviation)
  awk -v f="$(basename "$file")" -v g="$geometry" -v o="$opts, tolerance $tol" -v tu="$tu" -v du="$dev" -v ta="$ta" -v da="$da" -v tc="$tc" -v dc="$dc" \
    'BEGIN { printf "| %s | %s | %s | %d | %.3g | %d | %.3g | %.1f%% | %d | %.3g | %.1f%% |\n", f, g, o, tu, du, ta, da, 100 * ta / tu, tc, dc, 100 * tc / tu }'
}
header="| scene | geometry | options | uniform triangles | uniform max dev | adaptive triangles | adaptive max dev | adaptive / uniform | compact triangles | compact max dev | compact / uniform |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
# shellcheck disable=SC2059
printf "$header"
for entry in "${scenes[@]}"; do
  IFS='|' read -r file opts tol <<<"$entry"
  for geometry in hyperbolic elliptic; do row "$file" $geometry "$opts" "$tol"; done
done
echo
echo "== 1b. the same scenes in elliptic space within its injective radius (--fit 1.5 < pi / 2)"
# shellcheck disable=SC2059
printf "$header"
for entry in "${scenes[@]}"; do
  IFS='|' read -r file _ tol <<<"$entry"
  row "$file" elliptic "--fit 1.5" "$tol"
done

echo
echo "== 2. refinement speed (one core, items = output triangles, CPU time; best of $runs runs)"
# The machines are noisy (the same binary varies by 40% from run to run): each benchmark's
# fastest of RUNS runs, as section 3 takes the best wall time; each in a process of its own, as
# one conversion is (after a smaller run in the same process the large floor took 25% longer,
# probably from the memory the first run freed being faulted in again; not looked into).
bench_refine=$build/bench/convert/curvify_bench_refine
for name in $("$bench_refine" --benchmark_list_tests=true --benchmark_filter='BM_RefineFloor|BM_ConvertScene'); do
  for _ in $(seq "$runs"); do
    "$bench_refine" --benchmark_filter="^$name\$" --benchmark_counters_tabular=true 2>/dev/null |
      grep -E "^BM_|^Benchmark"
  done
done | awk '/^Benchmark/ { if (!header) header = $0; next }
            { if (!($1 in best) || $4 + 0 < cpu[$1]) { best[$1] = $0; cpu[$1] = $4 + 0 }
              if (!($1 in seen)) { seen[$1] = 1; order[++n] = $1 } }
            END { print header; for (i = 1; i <= n; ++i) print best[order[i]] }'

echo
echo "== 3. --refine none on a 1M-vertex, 2M-triangle GLB, against gltf-transform copy"
"$build/bench/io/curvify_bench_make_glb" "$work/grid.glb" >/dev/null
best_of() {
  local best_s="" best_kb=""
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
    read -r s kb <"$work/time"
    if [ -z "$best_s" ] || awk "BEGIN{exit !($s < $best_s)}"; then best_s=$s; best_kb=$kb; fi
  done
  echo "$best_s $best_kb"
}
read -r ours_s ours_kb < <(best_of "$curvify" "$work/grid.glb" -o "$work/none.glb" --refine none -q)
if [ -f "$cache/node_modules/@gltf-transform/cli/bin/cli.js" ]; then
  read -r theirs_s theirs_kb < <(best_of node "$cache/node_modules/@gltf-transform/cli/bin/cli.js" copy "$work/grid.glb" "$work/theirs.glb")
else
  theirs_s=nan theirs_kb=0
  echo "(gltf-transform not installed in $cache: run bench/io/run.sh once)"
fi
printf "| tool | wall (s) | peak RSS (MiB) |\n|---|---|---|\n"
awk -v s="$ours_s" -v kb="$ours_kb" 'BEGIN { printf "| curvify --refine none | %.2f | %.1f |\n", s, kb / 1024 }'
awk -v s="$theirs_s" -v kb="$theirs_kb" 'BEGIN { printf "| gltf-transform copy | %.2f | %.1f |\n", s, kb / 1024 }'
awk -v a="$ours_s" -v b="$theirs_s" 'BEGIN { if (b == b) printf "curvify takes %.0f%% of gltf-transform'"'"'s time (goal <= 33%%), goal <= 0.6 s\n", 100 * a / b }'

echo
echo "== 4. memory per output vertex"
for mode in adaptive compact; do
  /usr/bin/time -f "%e %M" -o "$work/time" "$curvify" "$work/scenes/floor_far.glb" -o "$work/mem.glb" \
    -q --radius 10 --tolerance 0.0004 --refine $mode --report "$work/mem.json"
  read -r s kb <"$work/time"
  vertices=$(field "$work/mem.json" vertices_out)
  awk -v m=$mode -v kb="$kb" -v v="$vertices" -v s="$s" -v t="$(field "$work/mem.json" triangles_out)" \
    'BEGIN { printf "%s: %d vertices, %d triangles out in %.2f s; peak RSS %.1f MiB = %.0f bytes per output vertex (goal <= 300)\n", m, v, t, s, kb / 1024, kb * 1024 / v }'
done

echo
echo "== 5. start-up: a tiny file"
tiny=$assets/glTF-Sample-Assets/Models/Triangle/glTF-Embedded/Triangle.gltf
[ -f "$tiny" ] || tiny=$work/scenes/room.glb
best=""
for _ in $(seq 10); do
  /usr/bin/time -f "%e" -o "$work/time" "$curvify" "$tiny" -o "$work/tiny.glb" -q
  s=$(cat "$work/time")
  if [ -z "$best" ] || awk "BEGIN{exit !($s < $best)}"; then best=$s; fi
done
echo "$(basename "$tiny"): best of 10 runs $best s wall (goal well under 0.1 s)"
