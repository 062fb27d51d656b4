#!/usr/bin/env bash
# Converts an asset library across a Slurm job array: each task takes one shard.
#   find /data/assets -name '*.glb' > inputs.txt
#   sbatch --array=1-32 slurm-array.sh
#SBATCH --job-name=curvify
#SBATCH --cpus-per-task=4
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --output=logs/curvify-%A-%a.out
set -euo pipefail
shards=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
curvify --inputs-from inputs.txt --shard "${SLURM_ARRAY_TASK_ID}/${shards}" \
        -o /data/converted --geometry hyperbolic --jobs "${SLURM_CPUS_PER_TASK:-4}" \
        --report "/data/reports/report-${SLURM_ARRAY_TASK_ID}.json"
