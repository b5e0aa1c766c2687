// The calibration workload of the controller-compute figures (src/harness/compute.hpp): one
// repetition of the kernel. Its time on the reference machine, idle, is
// harness::kReferenceCalibrationUs; rerun this there when the kernel changes.

#include <benchmark/benchmark.h>

#include "harness/compute.hpp"

namespace {

void BM_CalibrationRepetition(benchmark::State& state) {
  crawlbench::harness::CalibrationSampler sampler(1, 1);
  for (auto _ : state) sampler.after_tick();  // one timed repetition per tick
  const crawlbench::harness::Calibration c = sampler.result();
  state.counters["median_cpu_us"] = c.cpu_us;
  state.counters["reference_us"] = crawlbench::harness::kReferenceCalibrationUs;
  state.counters["speed_vs_reference"] = crawlbench::harness::kReferenceCalibrationUs / c.cpu_us;
}
BENCHMARK(BM_CalibrationRepetition)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
