#!/usr/bin/env bash
# Makes the meshopt-compressed inputs of curvify_meshopt_tests with gltfpack (scripts/gltfpack.sh)
# from the bundled data: for each model NAME, OUT/NAME/ gets
#   q.glb    quantized (gltfpack's defaults), not compressed: what the compressed ones decode to
#   c.glb    -c        (EXT_meshopt_compression)
#   cc.glb   -cc       (higher compression: the index sequence codec, filters)
#   q16.glb, c16.glb   -vp 16 -vt 14 -vn 12, without and with -c
#   cf.glb   -cf       (compressed, with an uncompressed fallback buffer beside it)
#   khr.glb  -cc -ce khr (KHR_meshopt_compression; vertex codec version 1)
#   source.glb  the bundled model itself (converted too, within the quantization error)
# Exit 77 (test skipped) when gltfpack is unavailable.
#   tests/io/make_meshopt_inputs.sh OUT
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
out=$1
models=$repo/tests/data/glTF-Sample-Assets/Models
inputs=(
  "Box $models/Box/glTF-Binary/Box.glb"
  "BoxTextured $models/BoxTextured/glTF/BoxTextured.gltf"
  "Fox $models/Fox/glTF-Binary/Fox.glb"
  "AnimatedMorphCube $models/AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb"
  "CesiumMan $models/CesiumMan/glTF-Binary/CesiumMan.glb"
  "lego $repo/samples/lego.glb"
)
pack() { bash "$repo/scripts/gltfpack.sh" "$@" >/dev/null; }
rm -rf "$out.partial"
for entry in "${inputs[@]}"; do
  read -r name file <<<"$entry"
  dir=$out.partial/$name
  mkdir -p "$dir"
  pack -i "$file" -o "$dir/q.glb" || exit $?
  pack -i "$file" -o "$dir/c.glb" -c
  pack -i "$file" -o "$dir/cc.glb" -cc
  pack -i "$file" -o "$dir/q16.glb" -vp 16 -vt 14 -vn 12
  pack -i "$file" -o "$dir/c16.glb" -vp 16 -vt 14 -vn 12 -c
  pack -i "$file" -o "$dir/cf.glb" -cf
  pack -i "$file" -o "$dir/khr.glb" -cc -ce khr
  case "$file" in
    *.glb) cp "$file" "$dir/source.glb" ;;
    *) echo "$file" >"$dir/source.path" ;;
  esac
done
rm -rf "$out"
mv "$out.partial" "$out"
