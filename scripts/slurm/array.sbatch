#!/usr/bin/env bash
# One shard of a crawlbench study per task of a Slurm job array. Submit with submit.sh (array +
# dependent merge), or by hand:
#   sbatch --array=0-99 --cpus-per-task=32 scripts/slurm/array.sbatch SUITE STUDY_DIR [run options]
# Task I of N runs `crawlbench run SUITE --shard I/N` into STUDY_DIR/shards/I; merge.sbatch merges
# them. A task that is requeued (node failure, preemption) continues its shard with --resume.
# CRAWLBENCH (environment) names the binary, default `crawlbench` on PATH.
#SBATCH --job-name=crawlbench-shard
#SBATCH --ntasks=1
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail

if [[ $# -lt 2 ]]; then
  echo "usage: sbatch --array=0-(N-1) array.sbatch SUITE STUDY_DIR [crawlbench run options]" >&2
  exit 2
fi
suite=$1
study=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?not a task of a Slurm job array (submit with sbatch --array)}"
: "${SLURM_ARRAY_TASK_COUNT:?}"
min=${SLURM_ARRAY_TASK_MIN:-0}
max=${SLURM_ARRAY_TASK_MAX:-$((SLURM_ARRAY_TASK_COUNT - 1))}
# Shards need the array to be 0..N-1 (or any contiguous range): --array=0-99, not 0-99:2.
if ((max - min + 1 != SLURM_ARRAY_TASK_COUNT)); then
  echo "array.sbatch: the array must be a contiguous range (got $min-$max, $SLURM_ARRAY_TASK_COUNT tasks)" >&2
  exit 2
fi
shard=$((SLURM_ARRAY_TASK_ID - min))
out="$study/shards/$shard"
resume=()
[[ -f $out/run.json ]] && resume=(--resume)
exec "${CRAWLBENCH:-crawlbench}" run "$suite" --shard "$shard/$SLURM_ARRAY_TASK_COUNT" \
  -j "${SLURM_CPUS_PER_TASK:-1}" -o "$out" "${resume[@]}" "$@"
