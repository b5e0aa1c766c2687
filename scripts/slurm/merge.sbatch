#!/usr/bin/env bash
# Merges the shards of a study run by array.sbatch into STUDY_DIR/merged (trials.jsonl sorted,
# trials.csv, summary.json, summary.md). Submit it to start after the array succeeded:
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/merge.sbatch STUDY_DIR
#SBATCH --job-name=crawlbench-merge
#SBATCH --ntasks=1
set -euo pipefail

if [[ $# -ne 1 ]]; then
  echo "usage: sbatch --dependency=afterok:ARRAY_JOB merge.sbatch STUDY_DIR" >&2
  exit 2
fi
study=$1
shopt -s nullglob
shards=("$study"/shards/*/)
if [[ ${#shards[@]} -eq 0 ]]; then
  echo "merge.sbatch: no shards under $study/shards" >&2
  exit 2
fi
rm -rf "$study/merged"
exec "${CRAWLBENCH:-crawlbench}" merge "${shards[@]}" -o "$study/merged"
