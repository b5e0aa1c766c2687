// The threshold search's model and design on synthetic trials with a known success curve.

#include "analysis/success_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

// A contour over two parameters (`crawlbench frontier` with a second --param): a step-height
// crossing that falls with the approach angle, and a transition that widens with it, searched at
// 4 slices of the angle with 120 trials each. The band at C = 0.95 must hold the whole contour,
// all 4 crossings at once, in 35 or more of 40 contours: a band that holds 95 % of contours
// passes with probability 0.95, pointwise intervals (about 0.95^4 = 81 %) with 0.13. The
// frontier's band does so by making each slice's interval hold at simultaneous_level; the
// pointwise intervals at 0.95 come from the same posteriors (the design does not depend on the
// level). Measured on 200 other contours: the band held 191, pointwise intervals 164.
TEST(ThresholdSearch, ASimultaneousBandHoldsTheWholeContour) {
  constexpr size_t kSlices = 4, kContours = 40;
  size_t band_held = 0, pointwise_held = 0;
  for (uint64_t contour = 0; contour < kContours; ++contour) {
    bool all_in_band = true, all_pointwise = true;
    for (size_t slice = 0; slice < kSlices; ++slice) {
      const double angle = static_cast<double>(slice) / (kSlices - 1);  // 0 .. 75 deg, scaled
      const LogisticTruth truth{0.40 - 0.15 * angle * angle, 0.01 + 0.01 * angle, 0.9,
                                Trend::kFalling};
      ThresholdSearchConfig config = step_range();
      config.confidence = simultaneous_level(0.95, kSlices);
      const LogisticThresholdPosterior posterior =
          testing::adaptive_posterior(config, truth, 120, 8, 7000 + contour * kSlices + slice);
      const ThresholdEstimate band = posterior.estimate();
      const ThresholdEstimate point = posterior.estimate(0.95);
      all_in_band &= band.lower <= truth.crossing && truth.crossing <= band.upper;
      all_pointwise &= point.lower <= truth.crossing && truth.crossing <= point.upper;
    }
    band_held += all_in_band;
    pointwise_held += all_pointwise;
  }
  EXPECT_GE(band_held, 35u);
  EXPECT_LE(pointwise_held, band_held) << "pointwise intervals are the narrower";
  std::printf("contours held by the simultaneous band: %zu of %zu; by pointwise intervals: %zu\n",
              band_held, kContours, pointwise_held);
}

TEST(ThresholdSearch, TheSimultaneousLevelIsBonferronis) {
  EXPECT_DOUBLE_EQ(simultaneous_level(0.95, 1), 0.95);
  EXPECT_DOUBLE_EQ(simultaneous_level(0.95, 5), 0.99);
  EXPECT_DOUBLE_EQ(simultaneous_level(0.9, 0), 0.9);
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
