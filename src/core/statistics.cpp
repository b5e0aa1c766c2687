#include "core/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace crawlbench::core {
namespace {

std::string format_value(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile: p must be in (0, 1)");
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

Interval wilson_interval(size_t successes, size_t trials, double confidence) {
  if (trials == 0) return {0.0, 1.0};
  if (successes > trials) throw std::invalid_argument("wilson_interval: successes > trials");
  const double z = normal_quantile(0.5 + confidence / 2.0);
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  // The interval holds p; rounding can put 10/10's upper end at 1 - 1e-16 (then a plot's error
  // bar is negative), so the ends are clamped to it.
  return {std::clamp(centre - half, 0.0, p), std::clamp(centre + half, p, 1.0)};
}

double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return boost::math::ibeta(a, b, x);
}

double demonstrated_reliability(size_t trials, size_t failures, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("demonstrated_reliability: confidence must be in (0, 1)");
  }
  if (failures > trials) throw std::invalid_argument("demonstrated_reliability: failures > trials");
  if (trials == 0 || failures == trials) return 0.0;
  const double n = static_cast<double>(trials);
  const double s = n - static_cast<double>(failures);
  if (failures == 0) return std::pow(1.0 - confidence, 1.0 / n);
  // P(successes >= s | R) = I_R(s, f + 1) rises monotonically in R: the R where it is 1 - C.
  return boost::math::ibeta_inv(s, static_cast<double>(failures) + 1.0, 1.0 - confidence);
}

std::optional<double> percentile(std::span<const double> values, double p) {
  if (values.empty()) return std::nullopt;
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile: p must be in [0, 100]");
  std::vector<double> x(values.begin(), values.end());
  std::sort(x.begin(), x.end());
  const double h = (static_cast<double>(x.size()) - 1.0) * p / 100.0;
  const size_t i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= x.size()) return x.back();
  return x[i] + (h - static_cast<double>(i)) * (x[i + 1] - x[i]);
}

std::optional<double> rms(std::span<const double> values) {
  if (values.empty()) return std::nullopt;
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

std::optional<double> mean(std::span<const double> values) {
  if (values.empty()) return std::nullopt;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

std::vector<Bin> bin_numeric(std::span<const double> values, size_t bin_count,
                             size_t max_distinct) {
  std::vector<Bin> bins;
  if (values.empty()) return bins;
  std::map<double, std::vector<size_t>> distinct;
  for (size_t i = 0; i < values.size(); ++i) {
    distinct[values[i]].push_back(i);
    if (distinct.size() > max_distinct) break;
  }
  if (distinct.size() <= max_distinct) {
    for (auto& [value, members] : distinct) {
      bins.push_back({format_value(value), value, value, std::move(members)});
    }
    return bins;
  }
  bin_count = std::max<size_t>(bin_count, 1);
  const auto [min_it, max_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *min_it, hi = *max_it;
  const double width = (hi - lo) / static_cast<double>(bin_count);
  for (size_t b = 0; b < bin_count; ++b) {
    const double lower = lo + width * static_cast<double>(b);
    const double upper = b + 1 == bin_count ? hi : lo + width * static_cast<double>(b + 1);
    // Built with a stream: GCC 12 warns falsely (-Wrestrict) on chained string '+' here.
    std::ostringstream label;
    label.precision(6);
    label << '[' << lower << ", " << upper << (b + 1 == bin_count ? ']' : ')');
    bins.push_back({label.str(), lower, upper, {}});
  }
  for (size_t i = 0; i < values.size(); ++i) {
    size_t b = static_cast<size_t>((values[i] - lo) / width);
    b = std::min(b, bin_count - 1);
    bins[b].members.push_back(i);
  }
  return bins;
}

std::vector<Bin> bin_by_quantile(std::span<const double> values, size_t bin_count,
                                 size_t min_per_bin) {
  std::vector<Bin> bins;
  if (values.empty()) return bins;
  std::vector<size_t> order(values.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return values[a] < values[b]; });
  const size_t n = values.size();
  const size_t count =
      std::clamp<size_t>(n / std::max<size_t>(min_per_bin, 1), 1, std::max<size_t>(bin_count, 1));
  size_t start = 0;
  for (size_t b = 0; b < count; ++b) {
    const size_t size = n / count + (b < n % count ? 1 : 0);
    Bin bin;
    bin.lower = values[order[start]];
    const bool last = b + 1 == count;
    bin.upper = last ? values[order[n - 1]] : values[order[start + size]];
    std::ostringstream label;
    label.precision(6);
    label << '[' << *bin.lower << ", " << *bin.upper << (last ? ']' : ')');
    bin.label = label.str();
    bin.members.assign(order.begin() + static_cast<std::ptrdiff_t>(start),
                       order.begin() + static_cast<std::ptrdiff_t>(start + size));
    std::sort(bin.members.begin(), bin.members.end());
    bins.push_back(std::move(bin));
    start += size;
  }
  return bins;
}

std::vector<Bin> bin_categorical(std::span<const std::string> values) {
  std::vector<Bin> bins;
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < values.size(); ++i) {
    auto [it, inserted] = index.emplace(values[i], bins.size());
    if (inserted) bins.push_back({values[i], std::nullopt, std::nullopt, {}});
    bins[it->second].members.push_back(i);
  }
  return bins;
}

}  // namespace crawlbench::core
