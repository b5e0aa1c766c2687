#include "harness/significance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crawlbench::harness {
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

}  // namespace crawlbench::harness
