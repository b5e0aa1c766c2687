// How many trials the adaptive threshold search saves against a uniform grid for the same
// interval width, on synthetic trials with a known logistic success curve over a 0.05-0.45 m
// step range, target P = 0.9, C = 0.95. Counters (per truth, over 100 seeded searches each):
//   adaptive_trials, adaptive_width_m, adaptive_coverage   the search at a fixed budget
//   grid_trials_same_width   the fewest trials a uniform grid (6, 11 or 21 points) needs for the
//                            same mean width, interpolated in log-log between measured budgets
//   grid_points              which grid that was
//   trials_saved_ratio       grid_trials_same_width / adaptive_trials (issue 21 asks >= 3)
// The argument is the curve's transition scale in mm (10-90 % over 4.4 scales).

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>

#include "analysis/synthetic_threshold.hpp"

namespace {

using crawlbench::analysis::ThresholdEstimate;
using crawlbench::analysis::ThresholdSearchConfig;
using crawlbench::analysis::testing::adaptive_search;
using crawlbench::analysis::testing::grid_search;
using crawlbench::analysis::testing::LogisticTruth;

constexpr size_t kSearches = 100;
constexpr size_t kBudget = 120;

double grid_mean_width(const ThresholdSearchConfig& config, const LogisticTruth& truth,
                       size_t points, size_t per_point) {
  double total = 0.0;
  for (uint64_t seed = 1; seed <= kSearches; ++seed) {
    const ThresholdEstimate e = grid_search(config, truth, points, per_point, 10'000 + seed);
    total += e.upper - e.lower;
  }
  return total / kSearches;
}

void BM_TrialsSavedAgainstAGrid(benchmark::State& state) {
  ThresholdSearchConfig config;
  config.lower = 0.05;
  config.upper = 0.45;
  config.target = 0.9;
  const LogisticTruth truth{0.27, static_cast<double>(state.range(0)) / 1000.0, 0.9};
  double width = 0.0;
  size_t covered = 0;
  for (auto _ : state) {
    width = 0.0;
    covered = 0;
    for (uint64_t seed = 1; seed <= kSearches; ++seed) {
      const ThresholdEstimate e = adaptive_search(config, truth, kBudget, 8, seed);
      width += e.upper - e.lower;
      covered += e.lower <= truth.crossing && truth.crossing <= e.upper;
    }
    width /= kSearches;
  }
  double best_trials = std::numeric_limits<double>::infinity();
  size_t best_points = 0;
  for (const size_t points : {6, 11, 21}) {
    double previous_trials = 0.0, previous_width = 0.0;
    for (size_t per_point = 5; per_point <= 320; per_point *= 2) {
      const double trials = static_cast<double>(points * per_point);
      const double w = grid_mean_width(config, truth, points, per_point);
      if (w <= width) {
        double needed = trials;
        if (previous_trials > 0.0) {  // log-log between the two budgets around the width
          const double slope = std::log(trials / previous_trials) / std::log(w / previous_width);
          needed = previous_trials * std::pow(width / previous_width, slope);
        }
        if (needed < best_trials) {
          best_trials = needed;
          best_points = points;
        }
        break;
      }
      previous_trials = trials;
      previous_width = w;
    }
  }
  state.counters["adaptive_trials"] = kBudget;
  state.counters["adaptive_width_m"] = width;
  state.counters["adaptive_coverage"] = static_cast<double>(covered) / kSearches;
  state.counters["grid_trials_same_width"] = best_trials;
  state.counters["grid_points"] = static_cast<double>(best_points);
  state.counters["trials_saved_ratio"] = best_trials / kBudget;
}
BENCHMARK(BM_TrialsSavedAgainstAGrid)
    ->Arg(5)
    ->Arg(15)
    ->Arg(30)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
