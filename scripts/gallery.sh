#!/usr/bin/env bash
# Regenerates the gallery in docs/images/: scripts/gallery.sh [BUILD_DIR]
# Makes the sample scenes, converts them with curvify and renders them with curvify-view (default
# auto exposure and tone map; one exposure per grid and per GIF):
# comparison grids (Euclidean / elliptic / hyperbolic, as in the paper's figures 6-8), the
# space scene forward and backward in elliptic space, one orbit GIF, the skinned and morphing
# feature scenes and the walker sample's figure and flag animated in three geometries (GIFs),
# and the images of docs/choosing.md. Needs a build with the viewer (-DCURVIFY_BUILD_VIEWER=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
images=docs/images
work="$build/gallery"  # converted scenes; not committed

cmake --build "$build" -j "${CURVIFY_JOBS:-2}" --target curvify curvify-view curvify-samples >/dev/null
curvify="$build/tools/curvify/curvify"
view="$build/tools/curvify-view/curvify-view"
[ -x "$view" ] || { echo "gallery.sh: $view missing: configure $build with -DCURVIFY_BUILD_VIEWER=ON" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work" "$images"
"$build/tools/curvify-samples/curvify-samples" "$work" >/dev/null

render() {  # render OUT ARGS...: one image, then its path
  local out=$1
  shift
  "$view" -q "$@" -o "$images/$out"
  echo "$images/$out"
}
convert_sample() {  # convert_sample SAMPLE NAME CURVIFY-ARGS...: the converted file's path
  local sample=$1 name=$2
  shift 2
  "$curvify" -q "$work/$sample.glb" -o "$work/$name.glb" "$@" >/dev/null
  echo "$work/$name.glb"
}

# --- The paper's figures 6-8: one source, three geometries, one camera for all. The eyes are
# outside each scene (lattice, lego) or at the museum's entrance (R from the default --fit 1).
grid=(--compare "euclidean,elliptic,hyperbolic" --size 320x240)
render lattice-compare.png "$work/lattice.glb" "${grid[@]}" --eye 3,2.2,5 --target 0,0,0
render lego-compare.png "$work/lego.glb" "${grid[@]}" --eye 0,16,30 --target 0,0,0 --fov 55
render museum-compare.png "$work/museum.glb" "${grid[@]}" --eye -11,1.8,2.5 --target 0,1.4,0 \
  --fov 70

# --- Space in elliptic space, from the flyby camera's start: forward toward the sun, and
# backward, where the antipodal image of the sun and the planets beyond it appears.
space_e=$(convert_sample space space-elliptic --geometry elliptic)
render space-elliptic-forward.png "$space_e" --size 480x320 --eye 0,3,24 --target 0,0,0 --fov 50
render space-elliptic-backward.png "$space_e" --size 480x320 --eye 0,3,24 --target 0,6,48 --fov 50

# --- One orbit of the hyperbolic lattice.
lattice_h=$(convert_sample lattice lattice-hyperbolic --geometry hyperbolic)
render lattice-hyperbolic-orbit.gif "$lattice_h" --frames 24 --orbit --size 240x180 --samples 2

# --- Animation in curved space (format version 3): the skinned feature column bending and the
# morphing box, in hyperbolic, elliptic and spherical space (the GIFs play the animations).
"$build/tools/curvify-samples/curvify-samples" "$work" skinned morphed >/dev/null
for g in hyperbolic elliptic spherical; do
  for scene in skinned morphed; do
    file=$(convert_sample "$scene" "$scene-$g" --geometry "$g")
    render "$scene-$g.gif" "$file" --frames 24 --fps 12 --size 160x160
  done
done

# --- The walker sample: the skinned figure walking through the museum's middle room (its camera
# walk_view, the first 3 s: three strides) and the morph-target flag waving (flag_view, two wave
# periods: the GIF loops), in hyperbolic, elliptic and spherical space.
for g in hyperbolic elliptic spherical; do
  file=$(convert_sample walker "walker-$g" --geometry "$g")
  render "walker-$g.gif" "$file" --camera walk_view --frames 24 --fps 8 --size 160x120
  render "flag-$g.gif" "$file" --camera flag_view --frames 24 --fps 12 --size 160x120
done

# --- docs/choosing.md: radius, placement, tolerance; hyperbolic, one camera a row.
# World placement keeps the lattice's beams joined at every radius (see the placement pair).
lattice_view=(--size 320x240 --eye "2,1.5,3.3" --target "0,0,0")
for fit in 0.5 1 2; do
  file=$(convert_sample lattice "lattice-fit-$fit" --geometry hyperbolic --fit "$fit" --placement world)
  render "choose-fit-$fit.png" "$file" "${lattice_view[@]}"
done
for placement in object world; do
  # --radius, not --fit: object placement fits R to the placed curved scene (docs/cli.md), and
  # the pair should differ in placement only (R = 1.76 is --fit 2 of the world placement).
  file=$(convert_sample lattice "lattice-$placement" --geometry hyperbolic --radius 1.76 --placement "$placement")
  render "choose-placement-lattice-$placement.png" "$file" "${lattice_view[@]}"
done
lego_view=(--size 320x240 --eye "0,17,17" --target "0,1,0" --fov 60)
for placement in object world; do
  file=$(convert_sample lego "lego-$placement" --geometry hyperbolic --radius 11.3 --placement "$placement")
  render "choose-placement-lego-$placement.png" "$file" "${lego_view[@]}"
done
for tolerance in none default; do
  case $tolerance in
    none) args=(--refine none) ;;
    default) args=() ;;
  esac
  file=$(convert_sample lego "lego-tolerance-$tolerance" --geometry hyperbolic --radius 11.3 "${args[@]}")
  render "choose-tolerance-$tolerance.png" "$file" "${lego_view[@]}"
done
