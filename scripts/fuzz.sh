#!/usr/bin/env bash
# Runs a libFuzzer campaign on crawlbench's fuzz targets (tests/fuzz), under ASan + UBSan.
#
#   scripts/fuzz.sh [TARGET|all] [SECONDS]
#
# TARGET: config, robot, mesh, heightmap, results, external_reply, or all (the default: each in
# turn). SECONDS: the most time per target (default 1800). A campaign also stops after
# FUZZ_RUNS executions (default 1000000). FUZZ_TIMEOUT (default 5) is the seconds one input may
# take before it counts as a hang: libFuzzer measures wall-clock time, so on a busy machine a
# niced campaign needs more (one seed of the robot target takes 1-2 s under ASan). Configures build-fuzz/ (FUZZ_BUILD_DIR) with clang-14
# and CRAWLBENCH_FUZZ=ON, builds the targets, writes each target's seed corpus (from the
# repository's files) and runs one fuzzing process at a time, niced. Needs clang-14 and
# libclang-rt-14-dev (scripts/install-deps.sh --fuzz).
#
# Output under build-fuzz/fuzz/: corpus/<target> (what the campaign found worth keeping),
# artifacts/<target>/ (crash-*, timeout-*, leak-*, oom-*: the findings), <target>.log. A finding
# is fixed in the source and its input copied to tests/fuzz/regressions/<target>/, which the
# normal test run (fuzz_regression_test) reads. Exit status: 0 when no target found anything.
set -euo pipefail
cd "$(dirname "$0")/.."

target=${1:-all}
seconds=${2:-1800}
runs=${FUZZ_RUNS:-1000000}
timeout=${FUZZ_TIMEOUT:-5}
build=${FUZZ_BUILD_DIR:-build-fuzz}
all_targets=(config robot mesh heightmap results external_reply)

if [[ $target == all ]]; then
  selected=("${all_targets[@]}")
else
  [[ " ${all_targets[*]} " == *" $target "* ]] || {
    echo "fuzz: unknown target '$target' (known: ${all_targets[*]} all)" >&2
    exit 2
  }
  selected=("$target")
fi

if [[ ! -f $build/CMakeCache.txt ]]; then
  nice -n 15 cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCRAWLBENCH_FUZZ=ON -DCRAWLBENCH_BUILD_BENCHMARKS=OFF \
    -DCRAWLBENCH_WITH_MPI=OFF
fi
build_targets=(crawlbench_fuzz_seeds)
for t in "${selected[@]}"; do build_targets+=("crawlbench_fuzz_$t"); done
nice -n 15 cmake --build "$build" -j2 --target "${build_targets[@]}"

out=$build/fuzz
# Sanitizer reports end the input as a finding; leaks are reported by libFuzzer (-detect_leaks).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
# Leaks inside third-party libraries on malformed files, each with its reason: tests/fuzz/lsan.supp.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0}
status=0
for t in "${selected[@]}"; do
  mkdir -p "$out/corpus/$t" "$out/seeds/$t" "$out/artifacts/$t"
  "$build/tests/fuzz/crawlbench_fuzz_seeds" "$t" "$out/seeds/$t"
  corpora=("$out/corpus/$t" "$out/seeds/$t")
  [[ -d tests/fuzz/regressions/$t ]] && corpora+=("tests/fuzz/regressions/$t")
  echo "fuzz: $t for at most $seconds s or $runs runs (log: $out/$t.log)" >&2
  set +e
  nice -n 15 "$build/tests/fuzz/crawlbench_fuzz_$t" -runs="$runs" -max_total_time="$seconds" \
    -rss_limit_mb=2048 -timeout="$timeout" -print_final_stats=1 -artifact_prefix="$out/artifacts/$t/" \
    "${corpora[@]}" >"$out/$t.log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t.log" | tail -1)
  time_s=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$out/$t.log" | tail -1)
  if [[ $rc -eq 0 ]]; then
    echo "fuzz: $t: ${execs:-?} executions in ${time_s:-?} s, no finding" >&2
  else
    echo "fuzz: $t: FINDING (exit $rc) after ${execs:-?} executions; see $out/$t.log and" \
      "$out/artifacts/$t/" >&2
    status=1
  fi
done
exit $status
