#!/usr/bin/env bash
# Runs the whole default test suite (the selection of scripts/test.sh: every test not labelled
# slow) under a sanitizer, in a build directory of its own.
#
#   scripts/sanitize.sh address [CTEST_ARGS...]   # ASan + UBSan (and LSan) in build-asan/
#   scripts/sanitize.sh thread  [CTEST_ARGS...]   # TSan in build-tsan/
#
# Builds with clang-14 (installed by `scripts/install-deps.sh --fuzz`), RelWithDebInfo at -O2
# with line tables, CRAWLBENCH_SANITIZE=address|thread; benchmarks and MPI stay on because the
# default run has tests of both (BenchCommand.*, MpiRun.*, RunDeterminism.TwoMpiRanks...).
# Extra arguments go to ctest (e.g. -R MpiRun to rerun a few tests).
#
# Environment: SANITIZE_BUILD_DIR (default build-asan or build-tsan), SANITIZE_JOBS (build and
# ctest parallelism, default 2), SANITIZE_TIMEOUT (ctest --timeout, seconds, default 3600; it
# only applies to tests without a TIMEOUT property of their own, which every gtest has: the
# builds multiply those by 20 (ASan) or 6 (TSan) instead, CRAWLBENCH_TEST_TIMEOUT_FACTOR).
# Measured slowdowns on 2 shared cores: ASan about 7-9x, TSan about 4x on physics tests, ASan
# up to 30x on the LiDAR closed-loop tests.
#
# Any report fails the run, also one in a child process whose exit status a test does not look
# at (the crawlbench CLI, MPI ranks, external controllers and benchmark programs are instrumented
# binaries of the same build and inherit the options below): every sanitizer writes its reports
# to BUILD/sanitizer-reports/<tool>.<pid> (log_path), which is emptied before the run and must
# still be empty after it; the script prints what it holds. halt_on_error stops the process at
# the first report, so the test fails as well.
#
# Suppressions, each entry with its reason (nothing of crawlbench's own code is suppressed):
#   tests/sanitizers/lsan.supp   leaks inside third-party libraries
#   tests/sanitizers/tsan.supp   TSan reports inside third-party libraries
# oneTBB: crawlbench's own hand-offs to oneTBB's parallel_for are made visible to TSan in the
# source (src/core/tsan.hpp), and TBB's header code is not instrumented
# (tests/sanitizers/tsan-ignore.txt), just like the Debian libtbb it calls; see
# tests/sanitizers/README.md.
#
# Exit status: 0 when every test passed and no sanitizer wrote a report.
set -euo pipefail
cd "$(dirname "$0")/.."

kind=${1:-}
case $kind in
  address) default_dir=build-asan ;;
  thread) default_dir=build-tsan ;;
  *)
    echo "usage: scripts/sanitize.sh address|thread [CTEST_ARGS...]" >&2
    exit 2
    ;;
esac
shift
build=${SANITIZE_BUILD_DIR:-$default_dir}
jobs=${SANITIZE_JOBS:-2}
timeout=${SANITIZE_TIMEOUT:-3600}
root=$PWD
supp=$root/tests/sanitizers

bash scripts/install-deps.sh --fuzz

# Each test's own TIMEOUT property (600 s unless it says otherwise) wins over ctest --timeout,
# so the builds multiply them: by 6 under TSan, by 20 under ASan. Physics tests ran about 4x
# (TSan) and 7-9x (ASan) slower than Release here, but the LiDAR closed-loop tests far more
# under ASan (our ray-scene and point-cloud code is instrumented, each scan millions of
# accesses): PaperExperimentsLidar.ObliqueStepRightFrontFirstWithExactRangesInMostPerturbed
# Trials took 2824 s (86 s in Release) and ...StairsDrivingPitchNear45DegInMostPerturbedTrials
# (about 190 s in Release) passed 3600 s under TSan but not under ASan on 2 loaded cores. The
# factor only bounds a hung test; no test's pass depends on it.
if [[ $kind == address ]]; then
  extra=(-DCRAWLBENCH_TEST_TIMEOUT_FACTOR=20)
else
  extra=(-DCRAWLBENCH_TEST_TIMEOUT_FACTOR=6)
fi
if [[ $kind == thread ]]; then
  # oneTBB's headers are compiled uninstrumented, like the library itself (see above).
  extra+=("-DCMAKE_CXX_FLAGS=-fsanitize-ignorelist=$supp/tsan-ignore.txt")
fi
flags="-O2 -gline-tables-only -DNDEBUG"
generator=()
command -v ninja >/dev/null && [[ ! -f $build/CMakeCache.txt ]] && generator=(-G Ninja)
nice -n 10 cmake -S . -B "$build" "${generator[@]}" -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags" \
  -DCRAWLBENCH_SANITIZE="$kind" -DCRAWLBENCH_BUILD_BENCHMARKS=ON -DCRAWLBENCH_WITH_MPI=ON \
  "${extra[@]}"

reports=$root/$build/sanitizer-reports
rm -rf "$reports"
mkdir -p "$reports"
# Set before the build too: gtest_discover_tests runs every test program when it is built.
common="halt_on_error=1:print_suppressions=0"
# One log_path for ASan, LSan and UBSan: they share one runtime, whose last options win.
if [[ $kind == address ]]; then
  export ASAN_OPTIONS="$common:abort_on_error=0:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:log_path=$reports/asan"
  export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0:log_path=$reports/asan"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/asan"
  # MPI ranks keep Open MPI's components loaded, so LSan can name the module of their leaks
  # (tests/sanitizers/lsan.supp).
  export OMPI_MCA_mca_base_component_disable_dlclose=1
else
  export TSAN_OPTIONS="$common:second_deadlock_stack=1:history_size=4:suppressions=$supp/tsan.supp:log_path=$reports/tsan"
fi

start=$(date +%s)
nice -n 10 cmake --build "$build" -j"$jobs"
echo "sanitize: build took $(($(date +%s) - start)) s" >&2
if compgen -G "$reports/*" >/dev/null; then
  echo "sanitize: reports while building (test discovery):" >&2
  cat "$reports"/* >&2
  exit 1
fi

start=$(date +%s)
set +e
if [[ $kind == address && $# -eq 0 ]]; then
  # The tests whose processes run Open MPI get the slow unwinder, which names Open MPI's leaks
  # (its libraries have no frame pointers; tests/sanitizers/lsan.supp); the rest keep the fast
  # one. Together the two passes are the selection of scripts/test.sh.
  mpi_tests='^(MpiRun\.|LocalSlurm\.SrunMpi|RunDeterminism\.TwoMpiRanks)'
  nice -n 10 ctest --test-dir "$build" -LE slow -E "$mpi_tests" --output-on-failure -j"$jobs" \
    --timeout "$timeout"
  status=$?
  ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0" nice -n 10 ctest --test-dir "$build" \
    -LE slow -R "$mpi_tests" --output-on-failure -j"$jobs" --timeout "$timeout"
  mpi_status=$?
  [[ $status -ne 0 ]] || status=$mpi_status
else
  # With ctest arguments (e.g. -R MpiRun) one pass; SANITIZE_SLOW_UNWIND=1 for MPI tests.
  [[ ${SANITIZE_SLOW_UNWIND:-0} == 1 && $kind == address ]] &&
    export ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0"
  nice -n 10 ctest --test-dir "$build" -LE slow --output-on-failure -j"$jobs" --timeout "$timeout" "$@"
  status=$?
fi
set -e
echo "sanitize: tests took $(($(date +%s) - start)) s (ctest exit $status)" >&2
if compgen -G "$reports/*" >/dev/null; then
  echo "sanitize: $(ls "$reports" | wc -l) sanitizer report file(s) in $reports:" >&2
  for f in "$reports"/*; do
    echo "==== $f" >&2
    cat "$f" >&2
  done
  status=1
fi
exit $status
