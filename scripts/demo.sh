#!/usr/bin/env bash
# Installs what is needed, builds curvify, and runs the main job on a bundled sample:
# converts samples/lattice.glb to hyperbolic and elliptic space and renders preview images.
#   scripts/demo.sh [OUTPUT_DIR]        (default demo-output)
# CURVIFY_BUILD_DIR picks the build folder (default build), CURVIFY_JOBS the build jobs (2).
set -euo pipefail
cd "$(dirname "$0")/.."

build=${CURVIFY_BUILD_DIR:-build}
bash scripts/setup.sh
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCURVIFY_BUILD_TESTS=OFF -DCURVIFY_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j "${CURVIFY_JOBS:-2}" --target curvify
# The viewer is optional (CURVIFY_BUILD_VIEWER): build it when the build folder has it.
if cmake --build "$build" --target help | grep -q '^curvify-view:'; then
  cmake --build "$build" -j "${CURVIFY_JOBS:-2}" --target curvify-view
fi

out=${1:-demo-output}
mkdir -p "$out"
sample=samples/lattice.glb  # committed; regenerate with scripts/make_samples.sh
view="$build/tools/curvify-view/curvify-view"

for geometry in hyperbolic elliptic; do
  "$build/tools/curvify/curvify" -q "$sample" -o "$out/lattice-$geometry.glb" --geometry "$geometry"
  echo "converted: $out/lattice-$geometry.glb"
  if [ -x "$view" ]; then
    # From outside the lattice, so that its bending shows (curvify-view --help: eye/target
    # are source coordinates, ported with the file's mapping).
    "$view" -q "$out/lattice-$geometry.glb" -o "$out/lattice-$geometry.png" --size 640x480 \
      --eye 3,2.2,5 --target 0,0,0
    echo "rendered:  $out/lattice-$geometry.png"
  fi
done
