#!/usr/bin/env bash
# Installs the dependencies (if missing), configures and builds crawlbench into build/.
# Usage: scripts/build.sh [extra cmake -D options]. CI=true turns warnings into errors.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

werror=OFF
[[ "${CI:-}" == "true" ]] && werror=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCRAWLBENCH_WERROR="$werror" "$@"
cmake --build build -j"$(nproc)"
