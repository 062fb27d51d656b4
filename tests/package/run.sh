#!/usr/bin/env bash
# Installs curvify from BUILD_DIR into a temporary prefix, builds tests/package/consumer
# against it (find_package(curvify), curvify::curvify, curvify_convert), and checks that the
# library API and the per-asset build rules both produce valid curved-space files.
#   tests/package/run.sh BUILD_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >/dev/null
"$work/prefix/bin/curvify-samples" "$work/assets" lattice museum >/dev/null
# A sanitizer build's static libraries need the sanitizer runtime: the consumer is built with
# the same compiler and -fsanitize flags (scripts/test.sh --sanitize).
consumer_args=()
if grep -q '^CURVIFY_SANITIZE:BOOL=ON' "$build/CMakeCache.txt"; then
  compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
  consumer_args+=("-DCMAKE_CXX_COMPILER=$compiler" -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined
                  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
fi
cmake -S "$here/consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
      "-DCONSUMER_ASSETS=$work/assets/lattice.glb;$work/assets/museum.glb" "${consumer_args[@]}" >/dev/null
cmake --build "$work/consumer" -j 2 >/dev/null

"$work/consumer/consumer" "$work/assets/lattice.glb" "$work/api.glb"
for f in "$work/api.glb" "$work/consumer/converted/lattice.glb" "$work/consumer/converted/museum.glb"; do
  [ -s "$f" ] || { echo "package test: $f was not written" >&2; exit 1; }
  "$work/prefix/bin/curvify-inspect" "$f" >/dev/null
done
grep -q '"elliptic"' "$work/consumer/converted/lattice.glb" || { echo "package test: GEOMETRY not applied" >&2; exit 1; }

# Only what changed is rebuilt: a second build runs no conversion.
if cmake --build "$work/consumer" -- -n | grep -q "curvify lattice"; then
  echo "package test: an up-to-date asset would be converted again" >&2
  exit 1
fi
touch "$work/assets/museum.glb"
cmake --build "$work/consumer" -- -n | grep -q "curvify museum" || { echo "package test: a changed asset is not reconverted" >&2; exit 1; }
echo "package test: passed"
