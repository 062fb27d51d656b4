#!/usr/bin/env bash
# The web viewer's frame time against curvify-view's on the same machine (docs/benchmarks.md):
# bench_render writes its 1M-triangle scene in each geometry, then bench_render (curvify-view's
# renderer, Mesa llvmpipe) and bench/web/frame_time.mjs (headless Chromium, SwiftShader) time
# 1920x1080 lit frames of the same orbit, alternating ROUNDS times so that machine load hits
# both alike.
#
#   bench/web/run.sh [BUILD_DIR] [ROUNDS] [FRAMES]      (defaults: build 2 8)
#
# Needs a build with -DCURVIFY_BUILD_BENCH=ON -DCURVIFY_BUILD_VIEWER=ON, and web/'s npm
# packages (npm ci in web/; the tests install them).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-build}
rounds=${2:-2}
frames=${3:-8}
cmake --build "$build" --target bench_render >/dev/null
bench="$build/bench/render/bench_render"
work="$build/bench-web"
mkdir -p "$work"
"$bench" --frames 0 --write "$work/scene-" >/dev/null
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for round in $(seq "$rounds"); do
  echo "--- round $round: curvify-view's renderer (bench_render)"
  "$bench" --frames "$frames" --warmup 2 | tail -n +2
  echo "--- round $round: web viewer in headless Chromium"
  node "$repo/bench/web/frame_time.mjs" --prefix "$work/scene-" --frames "$frames" --warmup 2
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
