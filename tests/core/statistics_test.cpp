#include "core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace crawlbench::core {
namespace {

// Reference values below were computed independently with SciPy 1.10 (Debian 12):
// scipy.stats.norm.ppf, scipy.stats.beta.ppf (the Clopper–Pearson bound is the
// beta quantile beta.ppf(1 - C, n - f, f + 1)) and numpy.percentile (its default "linear"
// method is Hyndman & Fan 7), and the Wilson formula typed from Wilson (1927).

TEST(NormalQuantile, MatchesScipy) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normal_quantile(0.01), -2.3263478740408408, 1e-12);  // printed in every z table
}

TEST(Wilson, MatchesScipyComputedValues) {
  struct Case {
    size_t k, n;
    double lower, upper;
  };
  const std::vector<Case> cases = {{8, 10, 0.4901624715366418, 0.9433178485456248},
                                   {0, 10, 0.0, 0.2775327998628892},
                                   {10, 10, 0.7224672001371107, 1.0},
                                   {95, 100, 0.8882495307680808, 0.9784563208456319},
                                   {1, 20, 0.008881448800795402, 0.23613119344674205}};
  for (const Case& c : cases) {
    const Interval i = wilson_interval(c.k, c.n);
    EXPECT_NEAR(i.lower, c.lower, 1e-12) << c.k << "/" << c.n;
    EXPECT_NEAR(i.upper, c.upper, 1e-12) << c.k << "/" << c.n;
  }
}

TEST(Wilson, NoTrialsIsNoEvidence) {
  const Interval i = wilson_interval(0, 0);
  EXPECT_EQ(i.lower, 0.0);
  EXPECT_EQ(i.upper, 1.0);
}

TEST(IncompleteBeta, KnownClosedForms) {
  // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b (by hand from the definition).
  EXPECT_NEAR(incomplete_beta(1, 1, 0.3), 0.3, 1e-14);
  EXPECT_NEAR(incomplete_beta(5, 1, 0.7), std::pow(0.7, 5), 1e-14);
  EXPECT_NEAR(incomplete_beta(1, 4, 0.2), 1 - std::pow(0.8, 4), 1e-14);
}

TEST(Reliability, ZeroFailuresIsTheSuccessRunFormula) {
  // 10 of 10 at 95 %: 0.05^(1/10) (by hand) = 0.7411344491069478 (scipy).
  EXPECT_NEAR(demonstrated_reliability(10, 0, 0.95), 0.7411344491069478, 1e-12);
  EXPECT_NEAR(demonstrated_reliability(10, 0, 0.80), 0.8513399225207846, 1e-12);
}

TEST(Reliability, WithFailuresMatchesClopperPearson) {
  EXPECT_NEAR(demonstrated_reliability(20, 1, 0.95), 0.7838938357931526, 1e-9);
  EXPECT_NEAR(demonstrated_reliability(30, 2, 0.90), 0.8321870563452138, 1e-9);
  EXPECT_NEAR(demonstrated_reliability(50, 5, 0.95), 0.8011669974835816, 1e-9);
}

TEST(Reliability, BoundIsWhereTheBinomialTailEqualsOneMinusC) {
  // By definition: at R_L, P(at most 1 failure in 20) = R^20 + 20 R^19 (1 - R) = 0.05.
  const double r = demonstrated_reliability(20, 1, 0.95);
  EXPECT_NEAR(std::pow(r, 20) + 20 * std::pow(r, 19) * (1 - r), 0.05, 1e-9);
}

TEST(Reliability, DegenerateCases) {
  EXPECT_EQ(demonstrated_reliability(0, 0, 0.95), 0.0);
  EXPECT_EQ(demonstrated_reliability(5, 5, 0.95), 0.0);
  EXPECT_THROW(demonstrated_reliability(5, 6, 0.95), std::invalid_argument);
}

TEST(Percentile, MatchesNumpyLinear) {
  const std::vector<double> x = {3, 1, 4, 1, 5, 9, 2, 6};
  EXPECT_DOUBLE_EQ(*percentile(x, 0), 1.0);
  EXPECT_DOUBLE_EQ(*percentile(x, 25), 1.75);
  EXPECT_DOUBLE_EQ(*percentile(x, 50), 3.5);
  EXPECT_NEAR(*percentile(x, 95), 7.95, 1e-12);
  EXPECT_DOUBLE_EQ(*percentile(x, 100), 9.0);
  EXPECT_FALSE(percentile(std::vector<double>{}, 50).has_value());
  EXPECT_DOUBLE_EQ(*percentile(std::vector<double>{7}, 95), 7.0);
}

TEST(Rms, ByHand) {
  const std::vector<double> x = {3, -4};
  EXPECT_DOUBLE_EQ(*rms(x), std::sqrt(12.5));
  EXPECT_FALSE(rms(std::vector<double>{}).has_value());
}

TEST(Wilson, TheIntervalHoldsTheRateExactlyAtZeroAndAtAll) {
  // 10 of 10 gave an upper end of 1 - 1e-16 by rounding, below the rate itself.
  for (size_t n : {1, 3, 10, 20, 37, 100, 1000}) {
    EXPECT_EQ(wilson_interval(n, n, 0.95).upper, 1.0) << n;
    EXPECT_EQ(wilson_interval(0, n, 0.95).lower, 0.0) << n;
    for (size_t k = 0; k <= n; k += std::max<size_t>(1, n / 7)) {
      const Interval i = wilson_interval(k, n, 0.95);
      const double p = static_cast<double>(k) / static_cast<double>(n);
      EXPECT_LE(i.lower, p) << k << "/" << n;
      EXPECT_GE(i.upper, p) << k << "/" << n;
    }
  }
}

TEST(Bins, DistinctValuesGetOneBinEach) {
  const std::vector<double> h = {0.3, 0.2, 0.3, 0.4, 0.2};
  const auto bins = bin_numeric(h);
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[0].label, "0.2");
  EXPECT_EQ(bins[0].members, (std::vector<size_t>{1, 4}));
  EXPECT_EQ(bins[2].members, (std::vector<size_t>{3}));
}

TEST(Bins, ContinuousValuesGetEqualWidthBins) {
  std::vector<double> x;
  for (int i = 0; i <= 20; ++i) x.push_back(i * 0.5);  // 0 .. 10
  const auto bins = bin_numeric(x, 4, 10);
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_EQ(bins[0].label, "[0, 2.5)");
  EXPECT_EQ(bins[3].label, "[7.5, 10]");
  EXPECT_EQ(bins[0].members.size(), 5u);  // 0, 0.5, ..., 2.0
  EXPECT_EQ(bins[3].members.size(), 6u);  // 7.5 .. 10, the last bin is closed
  size_t total = 0;
  for (const auto& b : bins) total += b.members.size();
  EXPECT_EQ(total, x.size());
}

TEST(Bins, ContinuousDrawsGetQuantileBinsOfAtLeastFiveTrials) {
  // 12 distinct draws, shuffled: 2 bins (12 / 5), of 6 each, edges at member values.
  const std::vector<double> x = {0.9, 0.1, 0.5, 0.3, 1.1, 0.7, 0.2, 1.0, 0.4, 0.8, 0.6, 0.0};
  const auto bins = bin_by_quantile(x, 5, 5);
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_EQ(bins[0].label, "[0, 0.6)");
  EXPECT_EQ(bins[1].label, "[0.6, 1.1]");
  EXPECT_EQ(bins[0].members, (std::vector<size_t>{1, 2, 3, 6, 8, 11}));  // ascending indices
  EXPECT_EQ(bins[1].members.size(), 6u);
  // At most bin_count bins; sizes differ by at most one; fewer than 5 values give one bin.
  std::vector<double> many;
  for (int i = 0; i < 103; ++i) many.push_back(std::sin(i * 1.7));
  const auto five = bin_by_quantile(many, 5, 5);
  ASSERT_EQ(five.size(), 5u);
  for (const auto& b : five) EXPECT_TRUE(b.members.size() == 20u || b.members.size() == 21u);
  EXPECT_EQ(bin_by_quantile(std::vector<double>{3, 1, 2}, 5, 5).size(), 1u);
  EXPECT_TRUE(bin_by_quantile(std::vector<double>{}, 5, 5).empty());
}

TEST(Bins, Categorical) {
  const std::vector<std::string> v = {"b", "a", "b"};
  const auto bins = bin_categorical(v);
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_EQ(bins[0].label, "b");
  EXPECT_EQ(bins[0].members, (std::vector<size_t>{0, 2}));
}

}  // namespace
}  // namespace crawlbench::core
