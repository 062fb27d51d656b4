#!/usr/bin/env bash
# Converts an asset library across a Slurm job array: task K of N converts shard K/N, so the N
# tasks together convert every input exactly once (tests/tools/slurm_array_test.sh runs it on a
# single-node Slurm with --array=1-4).
#   find /data/assets -name '*.glb' > inputs.txt
#   mkdir -p logs     # Slurm does not create the --output folder: without it every task
#                     # fails and leaves no log
#   sbatch --array=1-32 slurm-array.sh [INPUTS [OUTPUT_DIR [REPORT_DIR]]]
# INPUTS defaults to inputs.txt (in the folder sbatch ran in), OUTPUT_DIR to /data/converted,
# REPORT_DIR to /data/reports (created if missing): task K writes REPORT_DIR/report-K.json.
# The array must be 1-N (with any %limit); a task fails (non-zero exit) when any of its files
# failed, and its report says which.
#SBATCH --job-name=curvify
#SBATCH --cpus-per-task=4
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --output=logs/curvify-%A-%a.out
set -euo pipefail
shards=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
inputs=${1:-inputs.txt}
output=${2:-/data/converted}
reports=${3:-/data/reports}
mkdir -p "$reports"
curvify --inputs-from "$inputs" --shard "${SLURM_ARRAY_TASK_ID}/${shards}" \
        -o "$output" --geometry hyperbolic --jobs "${SLURM_CPUS_PER_TASK:-4}" \
        --report "$reports/report-${SLURM_ARRAY_TASK_ID}.json"
