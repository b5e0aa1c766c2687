// Scheduler benchmarks with the synthetic test runner (no physics): per-trial overhead of the
// harness (resolution, observer, record), and the speed-up from 1 to 2 worker threads on a
// CPU-bound trial. Numbers are reported, never asserted (tests/bench/CMakeLists.txt).

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <sstream>

#include "batch/records.hpp"
#include "batch/scheduler.hpp"
#include "batch/selection.hpp"
#include "batch/suite.hpp"
#include "synthetic_runner.hpp"

namespace crawlbench::batch {

using batch::expand_trials;
using batch::FinishedTrial;
using batch::read_suite_string;
using batch::record_line;
using batch::run_trials;
using batch::SchedulerOptions;
using batch::SuiteSpec;
namespace {

std::string suite_text(int work_per_step, int trials) {
  std::ostringstream s;
  s << "kind: suite\nname: bench\nseed: 1\n"
    << "success: {goal: {x_min_m: 2.0}, time_limit_s: 8}\n"
    << "command: {v_mps: 0.5}\n"
    << "physics: {dt_s: 0.01, work_per_step: " << work_per_step << "}\n"
    << "scenarios:\n"
    << "  - name: mc\n"
    << "    terrain: {height_m: {uniform: [0.1, 0.4]}}\n"
    << "    robot: {mass_kg: {normal: [47, 2]}}\n"
    << "    trials: " << trials << "\n";
  return s.str();
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

struct BatchStats {
  double wall_s = 0.0;
  double sim_s = 0.0;
  size_t trials = 0;
};

BatchStats run_batch(const SuiteSpec& suite, int jobs, bool isolate = false) {
  const auto refs = expand_trials(suite, {});
  batch::testing::SyntheticRunner runner;
  SchedulerOptions options;
  options.jobs = jobs;
  options.isolate = isolate;
  std::atomic<size_t> bytes{0};
  std::mutex mutex;
  BatchStats stats;
  const auto start = std::chrono::steady_clock::now();
  run_trials(suite, refs, runner, options, [&](FinishedTrial&& done) {
    bytes += record_line(done.record).size();  // the record is serialised as for trials.jsonl
    std::lock_guard<std::mutex> lock(mutex);
    stats.sim_s += done.record["metrics"].value("sim_time_s", 0.0);
    ++stats.trials;
  });
  stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  benchmark::DoNotOptimize(bytes.load());
  return stats;
}

/// Harness overhead per trial: a trial whose physics costs nothing (400 synthetic steps).
void BM_SchedulerOverheadPerTrial(benchmark::State& state) {
  const SuiteSpec suite = read_suite_string(suite_text(0, 200), "bench.yaml", ".");
  size_t trials = 0;
  for (auto _ : state) trials += run_batch(suite, 1).trials;
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SchedulerOverheadPerTrial)->Unit(benchmark::kMillisecond)->UseRealTime();

/// A fixed Monte Carlo suite of CPU-bound trials at -j1 and -j2, and the speed-up.
void BM_SpeedUpOneToTwoThreads(benchmark::State& state) {
  const SuiteSpec suite =
      read_suite_string(suite_text(static_cast<int>(state.range(0)), 40), "bench.yaml", ".");
  BatchStats one, two;
  for (auto _ : state) {
    one = run_batch(suite, 1);
    two = run_batch(suite, 2);
  }
  state.counters["trials_per_s_j1"] = static_cast<double>(one.trials) / one.wall_s;
  state.counters["trials_per_s_j2"] = static_cast<double>(two.trials) / two.wall_s;
  state.counters["speedup_1_to_2"] = one.wall_s / two.wall_s;
  state.counters["real_time_factor_j2"] = two.sim_s / two.wall_s;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(BM_SpeedUpOneToTwoThreads)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

/// Isolated workers (one forked process per trial): throughput and the peak memory of one
/// worker (getrusage(RUSAGE_CHILDREN) reports the largest child's peak RSS).
void BM_IsolatedWorkers(benchmark::State& state) {
  const SuiteSpec suite = read_suite_string(suite_text(200, 100), "bench.yaml", ".");
  BatchStats stats;
  for (auto _ : state) stats = run_batch(suite, 2, true);
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  state.counters["trials_per_s"] = static_cast<double>(stats.trials) / stats.wall_s;
  state.counters["peak_rss_per_worker_MiB"] = static_cast<double>(children.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_IsolatedWorkers)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

/// Memory over many trials: peak RSS after 2,000 and after 10,000 trials must not grow with
/// the count (no per-trial leak). Reported, not asserted.
void BM_MemoryOverManyTrials(benchmark::State& state) {
  const SuiteSpec small = read_suite_string(suite_text(0, 2000), "bench.yaml", ".");
  const SuiteSpec large = read_suite_string(suite_text(0, 10000), "bench.yaml", ".");
  double after_small = 0, after_large = 0;
  for (auto _ : state) {
    run_batch(small, 2);
    after_small = peak_rss_mib();
    run_batch(large, 2);
    after_large = peak_rss_mib();
  }
  state.counters["peak_rss_after_2k_MiB"] = after_small;
  state.counters["peak_rss_after_10k_MiB"] = after_large;
}
BENCHMARK(BM_MemoryOverManyTrials)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace crawlbench::batch

BENCHMARK_MAIN();
