#!/usr/bin/env bash
# The conformance sweep: every model of the test data, every variant (tests/data:
# every .gltf/.glb under glTF-Sample-Assets/, every .obj under obj/), and the feature scenes
# of curvify-samples --features and its walker sample (.glb and .gltf), each converted with
# default options into hyperbolic, elliptic and spherical space, and once more into hyperbolic
# space with Draco compression (--draco, its default quantization). For every conversion:
#   - it succeeds (the batch report says "ok");
#   - a second run writes byte-identical files;
#   - curvify-inspect passes on the output;
#   - the Khronos validator finds no error code in the output that it does not find in the
#     input (OBJ inputs and feature scenes: no error at all).
# Run by CTest in the normal and in the sanitizer build (test `conformance`), so under
# ASan+UBSan too. Known converter failures, while they are being fixed, are listed in
# tests/inspect/known_failures.txt (one "GEOMETRY PATH" a line, PATH relative to the data
# folder, or features/glb/NAME.glb and features/gltf/NAME.gltf); they are reported, not failed.
#   tests/inspect/conformance.sh BUILD_DIR [DATA_DIR]      (DATA_DIR: default tests/data)
# Exit: 0 passed, 1 a failure (each printed as "conformance: FAILED ...").
set -uo pipefail
build=$(cd "$1" && pwd)
repo=$(cd "$(dirname "$0")/../.." && pwd)
data=$(cd "${2:-$repo/tests/data}" && pwd)
curvify=$build/tools/curvify/curvify
inspect=$build/tools/curvify-inspect/curvify-inspect
samples=$build/tools/curvify-samples/curvify-samples
known_list=$repo/tests/inspect/known_failures.txt
work=$(mktemp -d "${TMPDIR:-/tmp}/curvify-conformance.XXXXXX")
trap 'rm -rf "$work"' EXIT
start=$SECONDS

failures=0
fail() {
  echo "conformance: FAILED: $*"
  failures=$((failures + 1))
}

# Known failures: "GEOMETRY PATH" -> reported as known, not failed.
declare -A known=()
if [ -f "$known_list" ]; then
  while read -r geometry path _; do
    [ -z "${geometry:-}" ] || [ "${geometry:0:1}" = "#" ] || known["$geometry $path"]=1
  done <"$known_list"
fi
declare -A known_seen=()
# check GEOMETRY PATH WHAT...: a failure unless GEOMETRY PATH is a known failure.
check_failed() {
  local geometry=$1 path=$2
  shift 2
  if [ -n "${known["$geometry $path"]:-}" ]; then
    echo "conformance: known failure: $geometry $path: $*"
    known_seen["$geometry $path"]=1
  else
    fail "$geometry $path: $*"
  fi
}

# The inputs, by source folder: the test data's glTF and OBJ trees, and the feature scenes.
mkdir -p "$work/in/features"
if ! "$samples" "$work/in/features/glb" --features >/dev/null ||
   ! "$samples" "$work/in/features/gltf" --features --gltf >/dev/null; then
  fail "curvify-samples --features"
fi
# The walker sample too: the samples' skinned figure and morphing flag (docs/samples.md).
if ! "$samples" "$work/in/features/glb" walker >/dev/null ||
   ! "$samples" "$work/in/features/gltf" walker --gltf >/dev/null; then
  fail "curvify-samples walker"
fi
roots=("$data/glTF-Sample-Assets" "$data/obj" "$work/in/features")
labels=("glTF-Sample-Assets" "obj" "features")
count=0
for root in "${roots[@]}"; do
  n=$(find "$root" -type f \( -name '*.gltf' -o -name '*.glb' -o -name '*.obj' \) | wc -l)
  [ "$n" -gt 0 ] || fail "no models under $root"
  count=$((count + n))
done
echo "conformance: $count inputs x 3 geometries (and hyperbolic with Draco), each converted twice"

# Converts each root in GEOMETRY into OUT/<label>/..., one batch a root; records per input
# whether it converted (report status) in $work/status-GEOMETRY.
# GEOMETRY+draco: the same with --draco.
convert_all() {
  local geometry=$1 out=$2
  local flags=(--geometry "${geometry%+draco}")
  [[ $geometry == *+draco ]] && flags+=(--draco)
  for i in "${!roots[@]}"; do
    local report="$out/${labels[$i]}.report.json"
    "$curvify" "${roots[$i]}" -o "$out/${labels[$i]}" "${flags[@]}" --quiet \
      --report "$report" >"$out/${labels[$i]}.log" 2>&1
    if [ ! -s "$report" ]; then
      fail "$geometry: curvify ${roots[$i]} wrote no report: $(head -c 300 "$out/${labels[$i]}.log")"
    fi
  done
}

for geometry in hyperbolic elliptic spherical hyperbolic+draco; do
  for run in 1 2; do
    mkdir -p "$work/run$run/$geometry"
    convert_all "$geometry" "$work/run$run/$geometry"
  done
  # Each input: converted (first run's report), and the two runs' files byte for byte.
  for i in "${!roots[@]}"; do
    report="$work/run1/$geometry/${labels[$i]}.report.json"
    [ -s "$report" ] || continue
    jq -r '.files[] | [.status, .input, .output, (.error // "")] | @tsv' "$report" >"$work/records.txt"
    while IFS=$'\t' read -r status input output error; do
      rel=${labels[$i]}/${input#"${roots[$i]}"/}
      [ "${labels[$i]}" = features ] || rel=${input#"$data"/}
      if [ "$status" != ok ]; then
        check_failed "$geometry" "$rel" "conversion: $status: ${error:0:400}"
        continue
      fi
      second=$work/run2/${output#"$work"/run1/}
      # The output and its side files (.bin, images) of both runs.
      stem=${output%.*}
      for file in "$output" "$stem".bin "$stem"_*; do
        [ -e "$file" ] || continue
        other=$work/run2/${file#"$work"/run1/}
        if ! cmp -s "$file" "$other"; then
          check_failed "$geometry" "$rel" "not deterministic: ${file##*/} differs between two runs"
        fi
      done
      [ -e "$second" ] || check_failed "$geometry" "$rel" "the second run wrote no ${second##*/}"
      printf '%s\t%s\t%s\n' "$geometry" "$rel" "$output" >>"$work/converted.txt"
      if [[ $input == *.gltf || $input == *.glb ]]; then
        printf '%s\t%s\n' "$rel" "$input" >>"$work/gltf-inputs.txt"
      fi
    done <"$work/records.txt"
  done
done
[ -s "$work/converted.txt" ] || { fail "nothing converted"; exit 1; }

# curvify-inspect on every output, one JSON line each.
cut -f3 "$work/converted.txt" >"$work/outputs.txt"
xargs -d '\n' "$inspect" --json <"$work/outputs.txt" >"$work/inspect.jsonl" 2>"$work/inspect.err"
while IFS=$'\t' read -r geometry rel output; do
  verdict=$(jq -r --arg f "$output" 'select(.file == $f) |
      if .passed then "passed" else ((.error // ([.checks[]? | select(.passed | not) | .name + ": " + (.worst // "")] | join("; "))) | .[0:400]) end' \
      "$work/inspect.jsonl" | head -n 1)
  if [ -z "$verdict" ]; then
    check_failed "$geometry" "$rel" "curvify-inspect printed nothing: $(grep -F "$output" "$work/inspect.err" | head -n 1)"
  elif [ "$verdict" != passed ]; then
    check_failed "$geometry" "$rel" "curvify-inspect: $verdict"
  fi
done <"$work/converted.txt"

# The validator: error codes of every glTF input and every output.
sort -u "$work/gltf-inputs.txt" -o "$work/gltf-inputs.txt"
validate() {  # FILE... -> "FILE<TAB>CODE" for each error
  bash "$repo/scripts/validate.sh" "$@" 2>&1 | awk '
    /^[^ ].*: [0-9]+ errors, / { file = $0; sub(/: [0-9]+ errors, .*/, "", file); next }
    /^[^ ].*: (validator failed|not found)/ { f = $0; sub(/: (validator failed|not found).*/, "", f); print f "\tUNREADABLE"; next }
    /^  error / { print file "\t" $2 }'
  return "${PIPESTATUS[0]}"
}
validator_status=0
cut -f2 "$work/gltf-inputs.txt" | xargs -d '\n' bash -c "$(declare -f validate); repo='$repo'; validate \"\$@\"" _ \
  >"$work/input-errors.txt" || validator_status=$?
if [ "$validator_status" -eq 77 ]; then
  echo "conformance: the Khronos validator is unavailable (scripts/validate.sh: node/npm); not validated"
else
  xargs -d '\n' bash -c "$(declare -f validate); repo='$repo'; validate \"\$@\"" _ \
    <"$work/outputs.txt" >"$work/output-errors.txt"
  while IFS=$'\t' read -r geometry rel output; do
    input=$(awk -F'\t' -v r="$rel" '$1 == r { print $2; exit }' "$work/gltf-inputs.txt")
    added=$(comm -13 <(awk -F'\t' -v f="$input" '$1 == f { print $2 }' "$work/input-errors.txt" | sort -u) \
                     <(awk -F'\t' -v f="$output" '$1 == f { print $2 }' "$work/output-errors.txt" | sort -u))
    if [ -n "$added" ]; then
      check_failed "$geometry" "$rel" "validator errors the input does not have: $(tr '\n' ' ' <<<"$added")"
    fi
  done <"$work/converted.txt"
fi

while IFS= read -r entry; do
  [ -z "$entry" ] || [ -n "${known_seen[$entry]:-}" ] ||
    echo "conformance: note: '$entry' in tests/inspect/known_failures.txt passes now; remove it"
done < <(printf '%s\n' "${!known[@]}" | sort)
conversions=$(wc -l <"$work/converted.txt")
echo "conformance: $conversions conversions checked, ${#known_seen[@]} known failures, $failures failures, $((SECONDS - start)) s"
[ "$failures" -eq 0 ]
