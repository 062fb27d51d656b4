#!/usr/bin/env bash
# Conformance: converts every model in ../shared/assets (one variant a model: .glb where there
# is one, else .gltf; plus every OBJ) in each geometry and both placements, then runs
# curvify-inspect and the Khronos glTF validator on every output. Any failure fails the test.
#   tests/inspect/conformance.sh BUILD_DIR ASSETS_DIR
set -uo pipefail
build=$1
assets=$2
repo=$(cd "$(dirname "$0")/../.." && pwd)
if [ ! -d "$assets" ]; then
  echo "conformance: SKIPPED: $assets is absent"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One variant a model keeps the run within the CI budget; the I/O round-trip tests cover
# every variant.
inputs=()
while IFS= read -r -d '' model; do
  pick=$(find "$model" -path '*/glTF-Binary/*.glb' | sort | head -n 1)
  [ -n "$pick" ] || pick=$(find "$model" -path '*/glTF/*.gltf' | sort | head -n 1)
  [ -n "$pick" ] && inputs+=("$pick")
done < <(find "$assets/glTF-Sample-Assets/Models" -mindepth 1 -maxdepth 1 -type d -print0 | sort -z)
while IFS= read -r -d '' obj; do inputs+=("$obj"); done < <(find "$assets/obj" -name '*.obj' -print0 | sort -z)
echo "conformance: ${#inputs[@]} models"

status=0
for geometry in euclidean elliptic spherical hyperbolic; do
  for placement in object world; do
    out="$work/$geometry-$placement"
    if ! "$build/tools/curvify/curvify" "${inputs[@]}" -o "$out" --geometry "$geometry" \
         --placement "$placement" --quiet --report "$out.json"; then
      echo "conformance: FAILED: curvify --geometry $geometry --placement $placement (report $out.json):"
      grep -o '"error":"[^"]*"' "$out.json" | head -n 5
      status=1
    fi
  done
done

mapfile -t outputs < <(find "$work" -name '*.glb' | sort)
echo "conformance: ${#outputs[@]} outputs"
if ! "$build/tools/curvify-inspect/curvify-inspect" "${outputs[@]}" > "$work/inspect.txt" 2>&1; then
  echo "conformance: FAILED: curvify-inspect:"
  grep -E 'FAIL|curvify-inspect:' "$work/inspect.txt" | head -n 20
  status=1
fi
if ! bash "$repo/scripts/validate.sh" "${outputs[@]}" > "$work/validate.txt" 2>&1; then
  echo "conformance: FAILED: glTF validator:"
  tail -n 20 "$work/validate.txt"
  status=1
fi
[ $status -eq 0 ] && echo "conformance: passed (${#outputs[@]} files inspected and validated)"
exit $status
