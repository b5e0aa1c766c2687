// The threshold search's model and design on synthetic trials with a known success curve.

#include "analysis/success_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "synthetic_threshold.hpp"

namespace crawlbench::analysis {
namespace {

using testing::adaptive_search;
using testing::grid_search;
using testing::LogisticTruth;

ThresholdSearchConfig step_range(Trend trend = Trend::kFalling) {
  ThresholdSearchConfig c;
  c.lower = 0.05;
  c.upper = 0.45;
  c.target = 0.9;
  c.confidence = 0.95;
  c.trend = trend;
  return c;
}

size_t covered(const ThresholdSearchConfig& config, const LogisticTruth& truth, size_t searches,
               uint64_t first_seed) {
  size_t hits = 0;
  for (uint64_t seed = first_seed; seed < first_seed + searches; ++seed) {
    const ThresholdEstimate e = adaptive_search(config, truth, 120, 8, seed);
    if (e.lower <= truth.crossing && truth.crossing <= e.upper) ++hits;
  }
  return hits;
}

// Issue 21's acceptance: at C = 0.95 the interval covers the true crossing in at least 93 of
// 100 repeated searches. (At exactly 95 % coverage, 93 or more happens with probability 0.82;
// the seeds are fixed, so the count is the same on every run.)
TEST(ThresholdSearch, ItsIntervalCoversTheTrueCrossingIn93Of100Searches) {
  const LogisticTruth truth{0.27, 0.015, 0.9, Trend::kFalling};
  EXPECT_GE(covered(step_range(), truth, 100, 1), 93u);
}

TEST(ThresholdSearch, CoversARisingCurveAndASteepOneAsOften) {
  const LogisticTruth rising{0.2, 0.02, 0.9, Trend::kRising};
  EXPECT_GE(covered(step_range(Trend::kRising), rising, 30, 500), 27u);
  const LogisticTruth steep{0.4, 0.004, 0.9, Trend::kFalling};
  EXPECT_GE(covered(step_range(), steep, 30, 900), 27u);
}

TEST(ThresholdSearch, ANarrowerIntervalThanAGridOfThreeTimesTheTrials) {
  // The benchmark (tests/bench/analysis) measures the ratio; this is the floor it must hold.
  const LogisticTruth truth{0.27, 0.015, 0.9, Trend::kFalling};
  double adaptive = 0.0, grid = 0.0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const ThresholdEstimate a = adaptive_search(step_range(), truth, 120, 8, seed);
    const ThresholdEstimate g = grid_search(step_range(), truth, 12, 30, seed);  // 360 trials
    adaptive += a.upper - a.lower;
    grid += g.upper - g.lower;
  }
  EXPECT_LT(adaptive, grid);
}

TEST(ThresholdSearch, SaysWhenTheCrossingLiesOutsideTheRange) {
  const LogisticTruth above{0.6, 0.01, 0.9, Trend::kFalling};  // succeeds over all the range
  const ThresholdEstimate high = adaptive_search(step_range(), above, 64, 8, 3);
  EXPECT_TRUE(high.above_range);
  EXPECT_FALSE(high.below_range);
  const LogisticTruth below{0.0, 0.01, 0.9, Trend::kFalling};  // fails over all the range
  const ThresholdEstimate low = adaptive_search(step_range(), below, 64, 8, 3);
  EXPECT_TRUE(low.below_range);
  EXPECT_FALSE(low.above_range);
}

TEST(ThresholdSearch, PlacesTrialsOnTheLatticeInsideTheRangeAndGathersThemAtTheCrossing) {
  const ThresholdSearchConfig config = step_range();
  LogisticThresholdPosterior posterior(config);
  const std::vector<double> first = posterior.next_batch(8);
  ASSERT_EQ(first.size(), 8u);
  const double step = (config.upper - config.lower) / LogisticThresholdPosterior::kStepsPerWidth;
  for (const double x : first) {
    EXPECT_GE(x, config.lower);
    EXPECT_LE(x, config.upper);
    const double k = (x - config.lower) / step;
    EXPECT_NEAR(k, std::round(k), 1e-9);
  }
  EXPECT_EQ(first, LogisticThresholdPosterior(config).next_batch(8)) << "deterministic";
  const LogisticTruth truth{0.27, 0.015, 0.9, Trend::kFalling};
  core::Rng rng(7);
  for (int batch = 0; batch < 12; ++batch) {
    for (const double x : posterior.next_batch(8)) {
      posterior.add(x, rng.bernoulli(truth.probability(x)));
    }
  }
  for (const double x : posterior.next_batch(8)) EXPECT_NEAR(x, 0.27, 0.06);
}

TEST(ThresholdSearch, ManyTrialsPinTheCurve) {
  const ThresholdSearchConfig config = step_range();
  const LogisticTruth truth{0.27, 0.015, 0.9, Trend::kFalling};
  LogisticThresholdPosterior posterior(config);
  for (int i = 0; i <= 40; ++i) {  // expected counts of 2000 trials at each point, no noise
    const double x = 0.05 + 0.01 * i;
    const size_t n = 2000;
    posterior.add(x, static_cast<size_t>(std::lround(n * truth.probability(x))), n);
  }
  const ThresholdEstimate e = posterior.estimate();
  EXPECT_NEAR(e.median, 0.27, 0.001);
  EXPECT_LT(e.upper - e.lower, 0.004);
  EXPECT_EQ(e.trials, 41u * 2000u);
  for (const double x : {0.2, 0.27, 0.3}) {
    const auto p = posterior.success_probability(x, 0.95);
    EXPECT_NEAR(p.mean, truth.probability(x), 0.01) << x;
    // 82,000 trials leave almost all the posterior on one lattice cell: the band is that narrow.
    EXPECT_LE(p.lower, p.upper);
    EXPECT_NEAR(p.lower, truth.probability(x), 0.01) << x;
    EXPECT_NEAR(p.upper, truth.probability(x), 0.01) << x;
  }
}

TEST(ThresholdSearch, RefusesAnEmptyRangeAndProbabilitiesOutsideTheOpenInterval) {
  ThresholdSearchConfig c = step_range();
  c.upper = c.lower;
  EXPECT_THROW(LogisticThresholdPosterior{c}, std::invalid_argument);
  c = step_range();
  c.target = 1.0;
  EXPECT_THROW(LogisticThresholdPosterior{c}, std::invalid_argument);
  c = step_range();
  c.confidence = 0.0;
  EXPECT_THROW(LogisticThresholdPosterior{c}, std::invalid_argument);
  LogisticThresholdPosterior posterior(step_range());
  EXPECT_THROW(posterior.add(NAN, true), std::invalid_argument);
  EXPECT_THROW(posterior.add(0.1, 3, 2), std::invalid_argument);
}

}  // namespace
}  // namespace crawlbench::analysis
