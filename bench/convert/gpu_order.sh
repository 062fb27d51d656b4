#!/usr/bin/env bash
# bench/convert/gpu_order.sh BUILD [OUT]: the GPU order's effect on the bundled samples
# (docs/benchmarks.md, "GPU order"). Converts samples/*.glb with BUILD's curvify, with and
# without --no-gpu-order, by default (hyperbolic, adaptive) and refined finely (--refine uniform
# --tolerance 0.0005: every mesh refined), and prints the vertex-cache figures of each set
# (curvify_bench_gpu_order). Also checks that both orders pass curvify-inspect.
set -euo pipefail
build=${1:?usage: gpu_order.sh BUILD [OUT]}
out=${2:-$(mktemp -d)}
repo=$(cd "$(dirname "$0")/../.." && pwd)
curvify=$build/tools/curvify/curvify
inspect=$build/tools/curvify-inspect/curvify-inspect
stats=$build/bench/convert/curvify_bench_gpu_order
mkdir -p "$out"
for mode in "default:" "refined:--refine uniform --tolerance 0.0005"; do
  name=${mode%%:*}
  flags=${mode#*:}
  for order in unordered ordered; do
    dir=$out/$name-$order
    mkdir -p "$dir"
    extra=()
    [ "$order" = unordered ] && extra=(--no-gpu-order)
    # shellcheck disable=SC2086
    "$curvify" "$repo"/samples/*.glb -o "$dir" -q --threads 1 $flags "${extra[@]}"
    "$inspect" "$dir"/*.glb >"$dir.inspect"
    echo "== $name, $order ($flags ${extra[*]})"
    "$stats" "$dir"/*.glb
  done
done
