#pragma once
/// One-sided significance tests between a baseline and a candidate run. Of a drop in success
/// probability: McNemar's exact test on paired trials (the same trial seeds in both runs),
/// Fisher's exact test and the pooled two-proportion z-test on unpaired runs. Of a slowdown of
/// the controller's tick beyond an allowed factor: the exact sign test on paired trials,
/// Mann-Whitney's U test on unpaired ones. Pure functions, no I/O. Used by the gate
/// (src/analysis/gate.hpp).

#include <cstddef>
#include <vector>

namespace crawlbench::analysis {

/// P(X >= k) for X ~ Binomial(n, p), summed exactly in log space (n up to millions).
double binomial_upper_tail(size_t k, size_t n, double p);

/// McNemar's test for paired binary outcomes, one-sided for a regression.
/// `regressions` (b): pairs where the baseline trial succeeded and the candidate failed;
/// `improvements` (c): the opposite. Concordant pairs carry no information. Under H0 (no
/// change) b ~ Binomial(b + c, 1/2) given b + c.
struct McNemarResult {
  size_t regressions = 0;   ///< b
  size_t improvements = 0;  ///< c
  /// Exact conditional p-value P(X >= b), X ~ Bin(b + c, 1/2); 1 when b + c = 0. Its
  /// false-alarm rate never exceeds the level: what the gate uses.
  double p_exact = 1.0;
  /// Mid-p: P(X > b) + P(X = b)/2 (Lancaster 1961); less conservative, reported only.
  double p_mid = 1.0;
};
McNemarResult mcnemar_regression(size_t regressions, size_t improvements);

/// Fisher's exact test of the 2x2 table (baseline k1 of n1, candidate k2 of n2), one-sided
/// for a lower candidate success probability: P(K2 <= k2) under the hypergeometric law of
/// K2 given both margins. Exact at any n, also when a rate is 0 or 1 (where the z-test's
/// variance vanishes). Throws std::invalid_argument when k > n.
double fisher_exact_regression(size_t k1, size_t n1, size_t k2, size_t n2);

/// The pooled two-proportion z-test, one-sided for p2 < p1: z = (p1 − p2)/sqrt(p(1 − p)
/// (1/n1 + 1/n2)), p pooled, p-value 1 − Φ(z). A large-sample approximation; reported
/// beside Fisher's. z = 0, p-value 0.5 when the pooled variance is 0 (both rates 0 or 1) or
/// a run is empty.
struct TwoProportionZ {
  double z = 0.0;
  double p_value = 0.5;
};
TwoProportionZ two_proportion_z_regression(size_t k1, size_t n1, size_t k2, size_t n2);

/// Whether a candidate's per-trial costs exceed `factor` times the baseline's (one-sided).
struct SlowdownTest {
  double p_value = 1.0;    ///< small: the candidate is slower than factor x baseline
  size_t n = 0;            ///< pairs with a nonzero difference (sign test); n1 + n2 (U test)
  double statistic = 0.0;  ///< pairs slower than the factor (sign test); U (U test)
  bool exact = true;       ///< false: U's normal approximation (more than 100 values)
};

/// The exact sign test on paired costs (candidate[i] and baseline[i] from the same trial):
/// d_i = ln(candidate[i] / baseline[i]) − ln(factor). H0: P(d > 0) <= 1/2, i.e. the median
/// slowdown is at most `factor`; p = P(X >= k), X ~ Bin(n, 1/2), k the pairs with d > 0 and n
/// those with d != 0. Exact, and it assumes nothing of the costs' distribution but independent
/// pairs (the Wilcoxon signed-rank test would also assume a symmetric d). Costs must be > 0,
/// factor > 0; throws std::invalid_argument otherwise or for unequal lengths.
SlowdownTest sign_test_slowdown(const std::vector<double>& candidate,
                                const std::vector<double>& baseline, double factor);

/// Mann-Whitney's U test on unpaired costs: candidate / factor against baseline, one-sided for
/// a larger candidate. U = #{(i, j): candidate[i] / factor > baseline[j]} + #{ties} / 2; p =
/// P(U >= u) under H0 (the candidate's costs are the baseline's times `factor` in
/// distribution: every assignment of the pooled values to the two groups equally likely).
/// Exact by counting those assignments (mid-ranks for ties) when n1 + n2 <= 100; beyond, the
/// normal approximation with tie and continuity corrections. Throws std::invalid_argument for
/// factor <= 0.
SlowdownTest mann_whitney_slowdown(const std::vector<double>& candidate,
                                   const std::vector<double>& baseline, double factor);

}  // namespace crawlbench::analysis
