#pragma once
// A TEST DOUBLE for threshold searches: trials whose success follows a known logistic curve,
// so a search's interval can be checked against the true crossing. Shared by
// success_curve_test (coverage) and tests/bench/analysis (trials saved against a grid).

#include <cmath>
#include <cstdint>
#include <vector>

#include "analysis/success_curve.hpp"
#include "core/rng.hpp"

namespace crawlbench::analysis::testing {

/// p(x) = σ(logit P ∓ (x − crossing)/scale): crosses P at `crossing`.
struct LogisticTruth {
  double crossing = 0.27;
  double scale = 0.015;
  double target = 0.9;
  Trend trend = Trend::kFalling;

  double probability(double x) const {
    const double sign = trend == Trend::kFalling ? -1.0 : 1.0;
    const double a = std::log(target / (1.0 - target)) + sign * (x - crossing) / scale;
    return 1.0 / (1.0 + std::exp(-a));
  }
};

/// The adaptive search: batches of `batch` trials placed by next_batch until `budget`.
inline LogisticThresholdPosterior adaptive_posterior(const ThresholdSearchConfig& config,
                                                     const LogisticTruth& truth, size_t budget,
                                                     size_t batch, uint64_t seed) {
  core::Rng rng(seed);
  LogisticThresholdPosterior posterior(config);
  while (posterior.trials() < budget) {
    for (const double x : posterior.next_batch(std::min(batch, budget - posterior.trials()))) {
      posterior.add(x, rng.bernoulli(truth.probability(x)));
    }
  }
  return posterior;
}

/// Its estimate at the configured confidence.
inline ThresholdEstimate adaptive_search(const ThresholdSearchConfig& config,
                                         const LogisticTruth& truth, size_t budget, size_t batch,
                                         uint64_t seed) {
  return adaptive_posterior(config, truth, budget, batch, seed).estimate();
}

/// The same model fitted to a uniform grid: `points` values over the range, `per_point`
/// trials at each.
inline ThresholdEstimate grid_search(const ThresholdSearchConfig& config,
                                     const LogisticTruth& truth, size_t points, size_t per_point,
                                     uint64_t seed) {
  core::Rng rng(seed);
  LogisticThresholdPosterior posterior(config);
  for (size_t i = 0; i < points; ++i) {
    const double x = config.lower + (config.upper - config.lower) * static_cast<double>(i) /
                                        static_cast<double>(points - 1);
    size_t successes = 0;
    for (size_t k = 0; k < per_point; ++k) successes += rng.bernoulli(truth.probability(x));
    posterior.add(x, successes, per_point);
  }
  return posterior.estimate();
}

}  // namespace crawlbench::analysis::testing
