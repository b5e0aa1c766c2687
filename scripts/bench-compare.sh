#!/usr/bin/env bash
# The project's own compute check (issue 22), information only: runs a short selection of the
# benchmarks and compares them with the committed baseline tests/bench/baseline.json, raw and
# normalised by the calibration each run measured (`crawlbench bench --compare`). CI machines
# differ and are shared, so nothing here fails the build; a benchmark that got slower shows as a
# normalised ratio well above 1.
#
#   scripts/bench-compare.sh            # compare (after scripts/build.sh)
#   scripts/bench-compare.sh --update   # rewrite the baseline from this machine (commit it)
set -euo pipefail
cd "$(dirname "$0")/.."

crawlbench=build/src/app/crawlbench
baseline=tests/bench/baseline.json
# The controller ticks, the map build and flat-ground physics: a minute in all.
programs=(control_bench controller_api_bench sim_bench batch_compute_bench)
filter='BM_PerceptionAndControlTick|BM_BuildMap|BM_Kanazawa_Builtin|BM_Leveling_Builtin|BM_Steps/0/1/0/50|BM_CalibrationRepetition'
args=("${programs[@]}" --filter "$filter" --min-time 0.5)

if [[ ${1:-} == --update ]]; then
  "$crawlbench" bench "${args[@]}" --out "$baseline"
  exit 0
fi
if ! "$crawlbench" bench "${args[@]}" --compare "$baseline"; then
  echo "bench-compare: the benchmarks did not run cleanly (information only, not a failure)" >&2
fi
exit 0
