// The calibration workload of the controller-compute figures (src/batch/compute.hpp): one
// repetition of the kernel. Its time on the reference machine, idle, is
// batch::kReferenceCalibrationUs; rerun this there when the kernel changes.

#include <benchmark/benchmark.h>

#include "batch/compute.hpp"

namespace {

void BM_CalibrationRepetition(benchmark::State& state) {
  crawlbench::batch::CalibrationSampler sampler(1, 1);
  for (auto _ : state) sampler.after_tick();  // one timed repetition per tick
  const crawlbench::batch::Calibration c = sampler.result();
  state.counters["median_cpu_us"] = c.cpu_us;
  state.counters["reference_us"] = crawlbench::batch::kReferenceCalibrationUs;
  state.counters["speed_vs_reference"] = crawlbench::batch::kReferenceCalibrationUs / c.cpu_us;
}
BENCHMARK(BM_CalibrationRepetition)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
