#!/usr/bin/env bash
# Submits a crawlbench study as a Slurm job array of N shards and a merge job that starts when
# every shard has succeeded. Prints the two job ids ("ARRAY_ID MERGE_ID").
#   scripts/slurm/submit.sh [-c CPUS_PER_TASK] [-p PARTITION] [-t TIME] SUITE STUDY_DIR N [run options]
# Results: STUDY_DIR/shards/I (one per task), STUDY_DIR/merged (the study), STUDY_DIR/logs.
# Other sbatch options can be given in the environment (SBATCH_ACCOUNT, SBATCH_QOS, ...).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

cpus=1
extra=()
while getopts "c:p:t:" opt; do
  case $opt in
    c) cpus=$OPTARG ;;
    p) extra+=(--partition "$OPTARG") ;;
    t) extra+=(--time "$OPTARG") ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [[ $# -lt 3 ]]; then
  echo "usage: submit.sh [-c CPUS] [-p PARTITION] [-t TIME] SUITE STUDY_DIR N [run options]" >&2
  exit 2
fi
suite=$(realpath "$1")
study=$(realpath -m "$2")
shards=$3
shift 3
mkdir -p "$study/logs"
array=$(sbatch --parsable "${extra[@]}" --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$study/logs/shard-%a.log" "$here/array.sbatch" "$suite" "$study" "$@")
array=${array%%;*}
merge=$(sbatch --parsable "${extra[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$study/logs/merge.log" "$here/merge.sbatch" "$study")
echo "$array ${merge%%;*}"
