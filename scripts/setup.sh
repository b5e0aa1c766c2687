#!/usr/bin/env bash
# Sets crawlbench up on a fresh Debian 12 machine (as root) and runs the main job: installs the
# packages, builds the command-line tool (only it: scripts/test.sh builds the tests and
# benchmarks), checks every shipped config, runs the default suite (trajectories of the
# failed trials recorded), prints its summary and writes the HTML report.
# Everything lands in results/default-<UTC timestamp>/ (report.html, summary.md, trials.jsonl...).
# Extra arguments go to `crawlbench run` (e.g. -j 4, --filter 'paper_*').
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/build.sh --target crawlbench
mapfile -t configs < <(git ls-files 'configs/*.yaml' 'terrains/*.yaml' 'assets/*.yaml' 2>/dev/null || true)
if [[ ${#configs[@]} -gt 0 ]]; then
  ./build/src/app/crawlbench validate "${configs[@]}" > /dev/null
fi
out="results/default-$(date -u +%Y%m%dT%H%M%SZ)"
./build/src/app/crawlbench run configs/suites/default.yaml -o "$out" --record failures "$@"
./build/src/app/crawlbench report "$out"
echo "setup: results and report in $out (open $out/report.html in a browser)" >&2
