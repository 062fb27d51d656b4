#!/usr/bin/env bash
# Regenerates the sample scenes: scripts/make_samples.sh [BUILD_DIR] [OUTPUT_DIR]
# The default OUTPUT_DIR is samples/, which is committed: tests/samples fails when the files
# there differ from what curvify-samples writes, so rerun this after changing the generator.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-samples}
cmake --build "$build" --target curvify-samples >/dev/null
"$build/tools/curvify-samples/curvify-samples" "$out"
