#!/usr/bin/env bash
# Builds crawlbench (installing what is missing) and runs the whole default test suite: every
# test labelled unit or integration. Studies labelled slow are opt-in:
#   ctest --test-dir build -L slow --output-on-failure
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/build.sh
ctest --test-dir build -LE slow --output-on-failure -j"$(nproc)" --timeout 900
