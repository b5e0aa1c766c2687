#include "analysis/significance.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace crawlbench::analysis {
namespace {

double log_choose(size_t n, size_t k) {
  return std::lgamma(static_cast<double>(n) + 1.0) - std::lgamma(static_cast<double>(k) + 1.0) -
         std::lgamma(static_cast<double>(n - k) + 1.0);
}

double binomial_pmf(size_t k, size_t n, double p) {
  if (p <= 0.0) return k == 0 ? 1.0 : 0.0;
  if (p >= 1.0) return k == n ? 1.0 : 0.0;
  return std::exp(log_choose(n, k) + static_cast<double>(k) * std::log(p) +
                  static_cast<double>(n - k) * std::log1p(-p));
}

}  // namespace

double binomial_upper_tail(size_t k, size_t n, double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("binomial_upper_tail: p not in [0, 1]");
  if (k == 0) return 1.0;
  if (k > n) return 0.0;
  double sum = 0.0;
  for (size_t i = k; i <= n; ++i) sum += binomial_pmf(i, n, p);
  return std::min(1.0, sum);
}

McNemarResult mcnemar_regression(size_t regressions, size_t improvements) {
  McNemarResult r;
  r.regressions = regressions;
  r.improvements = improvements;
  const size_t discordant = regressions + improvements;
  if (discordant == 0) return r;
  r.p_exact = binomial_upper_tail(regressions, discordant, 0.5);
  r.p_mid = binomial_upper_tail(regressions + 1, discordant, 0.5) +
            0.5 * binomial_pmf(regressions, discordant, 0.5);
  return r;
}

double fisher_exact_regression(size_t k1, size_t n1, size_t k2, size_t n2) {
  if (k1 > n1 || k2 > n2) throw std::invalid_argument("fisher_exact_regression: k > n");
  const size_t successes = k1 + k2;
  const size_t n = n1 + n2;
  // K2 ranges over [max(0, s - n1), min(n2, s)]; P(K2 = j) = C(n2, j) C(n1, s - j) / C(n, s).
  const size_t lowest = successes > n1 ? successes - n1 : 0;
  const double log_total = log_choose(n, successes);
  double sum = 0.0;
  for (size_t j = lowest; j <= k2; ++j) {
    sum += std::exp(log_choose(n2, j) + log_choose(n1, successes - j) - log_total);
  }
  return std::min(1.0, sum);
}

TwoProportionZ two_proportion_z_regression(size_t k1, size_t n1, size_t k2, size_t n2) {
  TwoProportionZ r;
  if (n1 == 0 || n2 == 0) return r;
  const double p1 = static_cast<double>(k1) / static_cast<double>(n1);
  const double p2 = static_cast<double>(k2) / static_cast<double>(n2);
  const double pooled = static_cast<double>(k1 + k2) / static_cast<double>(n1 + n2);
  const double variance =
      pooled * (1.0 - pooled) * (1.0 / static_cast<double>(n1) + 1.0 / static_cast<double>(n2));
  if (!(variance > 0.0)) return r;
  r.z = (p1 - p2) / std::sqrt(variance);
  r.p_value = 0.5 * std::erfc(r.z / std::sqrt(2.0));  // 1 - Phi(z)
  return r;
}

SlowdownTest sign_test_slowdown(const std::vector<double>& candidate,
                                const std::vector<double>& baseline, double factor) {
  if (candidate.size() != baseline.size()) {
    throw std::invalid_argument("sign_test_slowdown: unequal lengths");
  }
  if (!(factor > 0.0)) throw std::invalid_argument("sign_test_slowdown: factor <= 0");
  size_t slower = 0, nonzero = 0;
  for (size_t i = 0; i < candidate.size(); ++i) {
    if (!(candidate[i] > 0.0) || !(baseline[i] > 0.0)) {
      throw std::invalid_argument("sign_test_slowdown: costs must be > 0");
    }
    // Compared as ratios, not through logarithms: a ratio exactly at the factor is a tie.
    const double ratio = candidate[i] / baseline[i];
    if (ratio == factor) continue;
    ++nonzero;
    if (ratio > factor) ++slower;
  }
  SlowdownTest r;
  r.n = nonzero;
  r.statistic = static_cast<double>(slower);
  r.p_value = nonzero == 0 ? 1.0 : binomial_upper_tail(slower, nonzero, 0.5);
  return r;
}

SlowdownTest mann_whitney_slowdown(const std::vector<double>& candidate,
                                   const std::vector<double>& baseline, double factor) {
  if (!(factor > 0.0)) throw std::invalid_argument("mann_whitney_slowdown: factor <= 0");
  const size_t n1 = candidate.size(), n2 = baseline.size(), n = n1 + n2;
  SlowdownTest r;
  r.n = n;
  if (n1 == 0 || n2 == 0) return r;
  // Pooled values (candidate scaled by 1/factor first), mid-ranks doubled to stay integers.
  std::vector<std::pair<double, bool>> pooled;  // value, from the candidate
  for (double x : candidate) pooled.push_back({x / factor, true});
  for (double y : baseline) pooled.push_back({y, false});
  std::sort(pooled.begin(), pooled.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<size_t> doubled_rank(n);  // 2 x mid-rank (ranks from 1)
  double tie_term = 0.0;                // sum of t^3 - t over tie groups
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && pooled[j].first == pooled[i].first) ++j;
    for (size_t k = i; k < j; ++k) doubled_rank[k] = i + 1 + j;  // 2 x (i + 1 + j) / 2
    const double t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    i = j;
  }
  size_t doubled_sum = 0;  // 2 x the candidate's rank sum
  for (size_t k = 0; k < n; ++k) {
    if (pooled[k].second) doubled_sum += doubled_rank[k];
  }
  const double w = 0.5 * static_cast<double>(doubled_sum);
  r.statistic = w - 0.5 * static_cast<double>(n1) * static_cast<double>(n1 + 1);
  if (n <= 100) {
    // count[j][s]: assignments of j of the values seen so far to the candidate with doubled
    // rank sum s. Counts reach C(100, 50) ~ 1e29, exact enough in doubles for a p-value.
    const size_t max_sum = n * (n + 1);
    std::vector<std::vector<double>> count(n1 + 1, std::vector<double>(max_sum + 1, 0.0));
    count[0][0] = 1.0;
    for (size_t k = 0; k < n; ++k) {
      const size_t rank = doubled_rank[k];
      for (size_t j = std::min(k + 1, n1); j >= 1; --j) {
        for (size_t s = max_sum; s >= rank; --s) count[j][s] += count[j - 1][s - rank];
      }
    }
    double at_least = 0.0, total = 0.0;
    for (size_t s = 0; s <= max_sum; ++s) {
      total += count[n1][s];
      if (s >= doubled_sum) at_least += count[n1][s];
    }
    r.p_value = std::min(1.0, at_least / total);
    return r;
  }
  r.exact = false;
  const double dn1 = static_cast<double>(n1), dn2 = static_cast<double>(n2);
  const double dn = static_cast<double>(n);
  const double mean_u = 0.5 * dn1 * dn2;
  const double variance = dn1 * dn2 / 12.0 * ((dn + 1.0) - tie_term / (dn * (dn - 1.0)));
  if (!(variance > 0.0)) {
    r.p_value = r.statistic > mean_u ? 0.0 : 1.0;
    return r;
  }
  const double z = (r.statistic - mean_u - 0.5) / std::sqrt(variance);
  r.p_value = 0.5 * std::erfc(z / std::sqrt(2.0));
  return r;
}

}  // namespace crawlbench::analysis
