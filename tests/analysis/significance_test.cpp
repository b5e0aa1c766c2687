#include "analysis/significance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace crawlbench::analysis {
namespace {

// Hand-computed values (the formulas in the comments); the larger cases also agree with
// SciPy 1.10 (scipy.stats.binomtest, fisher_exact with alternative='greater', norm.sf).

TEST(BinomialUpperTail, HandValues) {
  EXPECT_DOUBLE_EQ(binomial_upper_tail(0, 5, 0.3), 1.0);
  EXPECT_DOUBLE_EQ(binomial_upper_tail(6, 5, 0.3), 0.0);
  EXPECT_NEAR(binomial_upper_tail(10, 10, 0.5), 1.0 / 1024.0, 1e-15);        // 2^-10
  EXPECT_NEAR(binomial_upper_tail(2, 3, 0.5), 4.0 / 8.0, 1e-15);             // (3 + 1)/8
  EXPECT_NEAR(binomial_upper_tail(2, 2, 0.3), 0.09, 1e-15);                  // 0.3^2
  EXPECT_NEAR(binomial_upper_tail(7, 20, 0.3), 0.39199018779907556, 1e-12);  // binom.sf(6)
  EXPECT_DOUBLE_EQ(binomial_upper_tail(1, 4, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(binomial_upper_tail(4, 4, 1.0), 1.0);
}

TEST(McNemar, EveryPairRegressed) {
  // 10 discordant pairs, all regressions: P(X >= 10 | Bin(10, 1/2)) = 2^-10.
  const McNemarResult r = mcnemar_regression(10, 0);
  EXPECT_NEAR(r.p_exact, 1.0 / 1024.0, 1e-15);
  EXPECT_NEAR(r.p_mid, 0.5 / 1024.0, 1e-15);  // P(X > 10) + P(X = 10)/2
}

TEST(McNemar, MixedPairs) {
  // b = 5, c = 1: P(X >= 5 | Bin(6, 1/2)) = (C(6,5) + C(6,6))/64 = 7/64; mid-p = (1 + 6/2)/64.
  const McNemarResult r = mcnemar_regression(5, 1);
  EXPECT_NEAR(r.p_exact, 7.0 / 64.0, 1e-15);
  EXPECT_NEAR(r.p_mid, 4.0 / 64.0, 1e-15);
  EXPECT_EQ(r.regressions, 5u);
  EXPECT_EQ(r.improvements, 1u);
}

TEST(McNemar, ImprovementsAreNoRegression) {
  // b = 0, c = 4: P(X >= 0) = 1; mid-p = P(X > 0) + P(X = 0)/2 = 15/16 + 1/32.
  const McNemarResult r = mcnemar_regression(0, 4);
  EXPECT_DOUBLE_EQ(r.p_exact, 1.0);
  EXPECT_NEAR(r.p_mid, 15.0 / 16.0 + 1.0 / 32.0, 1e-15);
}

TEST(McNemar, NoDiscordantPairsIsNoEvidence) {
  const McNemarResult r = mcnemar_regression(0, 0);
  EXPECT_DOUBLE_EQ(r.p_exact, 1.0);
  EXPECT_DOUBLE_EQ(r.p_mid, 1.0);
}

TEST(Fisher, AllVersusNone) {
  // Baseline 10/10, candidate 0/10: the one table at least this extreme, 1/C(20, 10).
  EXPECT_NEAR(fisher_exact_regression(10, 10, 0, 10), 1.0 / 184756.0, 1e-18);
}

TEST(Fisher, SmallTable) {
  // Baseline 3/4, candidate 1/4, 4 successes in all: P(K2 = k) = C(4, k) C(4, 4 - k)/C(8, 4);
  // P(K2 <= 1) = (1 + 16)/70.
  EXPECT_NEAR(fisher_exact_regression(3, 4, 1, 4), 17.0 / 70.0, 1e-15);
  // The other direction: P(K2 <= 3) = 1 - P(K2 = 4) = 69/70 (a sum of four terms, each
  // through lgamma: a few ulp of 1).
  EXPECT_NEAR(fisher_exact_regression(1, 4, 3, 4), 69.0 / 70.0, 1e-14);
}

TEST(Fisher, LargerTableMatchesScipy) {
  EXPECT_NEAR(fisher_exact_regression(18, 20, 11, 20), 0.015475152571926765, 1e-12);
}

TEST(Fisher, EqualRatesAreNotSignificant) {
  EXPECT_DOUBLE_EQ(fisher_exact_regression(10, 10, 10, 10), 1.0);
  EXPECT_GT(fisher_exact_regression(5, 10, 5, 10), 0.5);
}

TEST(Fisher, RefusesMoreSuccessesThanTrials) {
  EXPECT_THROW(fisher_exact_regression(11, 10, 0, 10), std::invalid_argument);
}

TEST(TwoProportionZ, HandValues) {
  // 3/4 vs 1/4: pooled 1/2, se = sqrt(1/4 (1/4 + 1/4)) = sqrt(1/8), z = 0.5/se = sqrt(2);
  // 1 - Phi(1.41421) = 0.0786496 (normal table).
  const TwoProportionZ a = two_proportion_z_regression(3, 4, 1, 4);
  EXPECT_NEAR(a.z, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(a.p_value, 0.07864960352514251, 1e-12);
  // 18/20 vs 11/20: pooled 29/40, z = 0.35/sqrt(29/40 * 11/40 * 1/10) = 2.47875.
  const TwoProportionZ b = two_proportion_z_regression(18, 20, 11, 20);
  EXPECT_NEAR(b.z, 2.4787498112877886, 1e-12);
  EXPECT_NEAR(b.p_value, 0.006592187487418481, 1e-12);
}

TEST(TwoProportionZ, DegenerateVarianceIsNoEvidence) {
  const TwoProportionZ r = two_proportion_z_regression(10, 10, 10, 10);
  EXPECT_DOUBLE_EQ(r.z, 0.0);
  EXPECT_DOUBLE_EQ(r.p_value, 0.5);
  EXPECT_DOUBLE_EQ(two_proportion_z_regression(0, 0, 1, 2).p_value, 0.5);
}

// Expected values of the slowdown tests: enumerated by brute force over every assignment of the
// pooled values (Mann-Whitney) or read off the binomial law (sign test), as fractions.

TEST(SignTestSlowdown, EveryPairSlowerThanTheFactorGivesTwoToTheMinusN) {
  const std::vector<double> candidate = {3, 3, 3, 3, 3}, baseline = {1, 1, 1, 1, 1};
  const SlowdownTest r = sign_test_slowdown(candidate, baseline, 1.5);
  EXPECT_EQ(r.n, 5u);
  EXPECT_DOUBLE_EQ(r.statistic, 5.0);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0 / 32.0);
  // The same costs within the factor: no evidence at all.
  EXPECT_DOUBLE_EQ(sign_test_slowdown(baseline, baseline, 1.5).p_value, 1.0);
}

TEST(SignTestSlowdown, CountsRatiosAboveTheFactorAndDropsTies) {
  // Ratios 1.6, 1.4, 2, 1.7, 1.2, 3, 1.55, 1.0 against 1.5: 5 of 8 above; P(Bin(8, 1/2) >= 5)
  // = (56 + 28 + 8 + 1) / 256 = 93/256.
  const std::vector<double> candidate = {1.6, 1.4, 2, 1.7, 1.2, 3, 1.55, 1.0};
  const std::vector<double> baseline(8, 1.0);
  const SlowdownTest r = sign_test_slowdown(candidate, baseline, 1.5);
  EXPECT_EQ(r.n, 8u);
  EXPECT_DOUBLE_EQ(r.statistic, 5.0);
  EXPECT_NEAR(r.p_value, 93.0 / 256.0, 1e-15);
  // A ratio exactly at the factor is a tie: dropped from n.
  const SlowdownTest tie = sign_test_slowdown({3, 2, 2}, {2, 1, 1}, 1.5);
  EXPECT_EQ(tie.n, 2u);
  EXPECT_DOUBLE_EQ(tie.p_value, 0.25);
}

TEST(SignTestSlowdown, RefusesWhatIsNotACost) {
  EXPECT_THROW(sign_test_slowdown({1, 2}, {1}, 1.5), std::invalid_argument);
  EXPECT_THROW(sign_test_slowdown({0}, {1}, 1.5), std::invalid_argument);
  EXPECT_THROW(sign_test_slowdown({1}, {1}, 0.0), std::invalid_argument);
}

TEST(MannWhitneySlowdown, ExactValuesAgainstEnumeration) {
  // Complete separation of 3 and 3: 1 of C(6, 3) = 20 assignments.
  SlowdownTest r = mann_whitney_slowdown({3, 4, 5}, {1, 2, 2.5}, 1.0);
  EXPECT_DOUBLE_EQ(r.statistic, 9.0);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.p_value, 1.0 / 20.0, 1e-15);
  // Interleaved 4 and 4: U = 10, 24 of 70 assignments have U >= 10.
  r = mann_whitney_slowdown({3, 1, 5, 4}, {2, 2.5, 0.5, 6}, 1.0);
  EXPECT_DOUBLE_EQ(r.statistic, 10.0);
  EXPECT_NEAR(r.p_value, 12.0 / 35.0, 1e-15);
  // Ties across the groups (mid-ranks): U = 8, 2/7.
  r = mann_whitney_slowdown({2, 2, 3, 5}, {1, 2, 4}, 1.0);
  EXPECT_DOUBLE_EQ(r.statistic, 8.0);
  EXPECT_NEAR(r.p_value, 2.0 / 7.0, 1e-15);
  // The factor scales the candidate first: {6, 8, 10} / 1.5 = {4, 5.33, 6.67} against
  // {2, 3, 4, 5}: a tie at 4, U = 10.5, p = 3/35.
  r = mann_whitney_slowdown({6, 8, 10}, {2, 3, 4, 5}, 1.5);
  EXPECT_DOUBLE_EQ(r.statistic, 10.5);
  EXPECT_NEAR(r.p_value, 3.0 / 35.0, 1e-15);
}

TEST(MannWhitneySlowdown, LargeSamplesUseTheNormalApproximation) {
  // 60 and 60, x_i = i + 0.5, y_i = i + 1 (i = 0..59): U = 1770 of 3600, E[U] = 1800,
  // Var[U] = 60·60·121/12; z = (1770 − 1800 − 0.5)/sqrt(36300) = −0.160083, p = 1 − Φ(z).
  std::vector<double> x, y;
  for (int i = 0; i < 60; ++i) {
    x.push_back(i + 0.5);
    y.push_back(i + 1.0);
  }
  const SlowdownTest r = mann_whitney_slowdown(x, y, 1.0);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.statistic, 1770.0);
  EXPECT_NEAR(r.p_value, 0.5635923442716833, 1e-12);
  // Every candidate value 3x: far beyond an allowed 1.5x.
  std::vector<double> slow;
  for (double v : y) slow.push_back(3.0 * v);
  EXPECT_LT(mann_whitney_slowdown(slow, y, 1.5).p_value, 1e-6);
  // At the boundary of the exact range (50 + 50) the exact count is used.
  EXPECT_TRUE(mann_whitney_slowdown(std::vector<double>(x.begin(), x.begin() + 50),
                                    std::vector<double>(y.begin(), y.begin() + 50), 1.0)
                  .exact);
}

}  // namespace
}  // namespace crawlbench::analysis
