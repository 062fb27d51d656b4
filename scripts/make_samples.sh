#!/usr/bin/env bash
# Regenerates the sample scenes: scripts/make_samples.sh [BUILD_DIR] [OUTPUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-samples}
cmake --build "$build" --target curvify-samples >/dev/null
"$build/tools/curvify-samples/curvify-samples" "$out"
