#!/usr/bin/env bash
# Sets crawlbench up on a fresh Debian 12 machine (as root) and runs the main job: installs the
# packages, builds, checks every shipped config, runs the default suite and prints its summary.
# Results and the report (summary.md) land in results/default-<UTC timestamp>/.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/build.sh
mapfile -t configs < <(git ls-files 'configs/*.yaml' 'terrains/*.yaml' 'assets/*.yaml' 2>/dev/null || true)
if [[ ${#configs[@]} -gt 0 ]]; then
  ./build/src/app/crawlbench validate "${configs[@]}" > /dev/null
fi
./build/src/app/crawlbench run configs/suites/default.yaml "$@"
