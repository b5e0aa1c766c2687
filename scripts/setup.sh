#!/usr/bin/env bash
# Sets crawlbench up on a fresh Debian 12 machine (as root): installs the packages, builds,
# and checks every shipped config with `crawlbench validate`.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/build.sh
mapfile -t configs < <(git ls-files 'configs/*.yaml' 'terrains/*.yaml' 'assets/*.yaml' 2>/dev/null || true)
if [[ ${#configs[@]} -gt 0 ]]; then
  ./build/src/app/crawlbench validate "${configs[@]}"
fi
echo "setup: built build/src/app/crawlbench; try: ./build/src/app/crawlbench --help" >&2
