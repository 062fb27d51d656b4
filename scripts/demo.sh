#!/usr/bin/env bash
# Installs what is needed, builds curvify, and runs the main job on a bundled sample:
# converts a sample scene to hyperbolic and elliptic space and renders preview images.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCURVIFY_BUILD_TESTS=OFF -DCURVIFY_BUILD_BENCH=OFF >/dev/null
cmake --build build -j "${CURVIFY_JOBS:-2}"

out=${1:-demo-output}
mkdir -p "$out"
bash scripts/make_samples.sh build "$out/samples" >/dev/null
sample="$out/samples/lattice.glb"

for geometry in hyperbolic elliptic; do
  build/tools/curvify/curvify "$sample" -o "$out/lattice-$geometry.glb" --geometry "$geometry"
  echo "converted: $out/lattice-$geometry.glb"
  if [ -x build/tools/curvify-view/curvify-view ]; then
    build/tools/curvify-view/curvify-view "$out/lattice-$geometry.glb" -o "$out/lattice-$geometry.png" --size 640x480
    echo "rendered:  $out/lattice-$geometry.png"
  fi
done
