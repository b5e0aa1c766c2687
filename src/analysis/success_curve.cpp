#include "analysis/success_curve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace crawlbench::analysis {

namespace {

/// log(1 + e^z) without overflow.
double softplus(double z) { return std::max(z, 0.0) + std::log1p(std::exp(-std::abs(z))); }

double sigmoid(double z) {
  return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
}

constexpr double kSmallestScale = 1e-3;  // of the range's width
constexpr double kLargestScale = 1.0;
/// Cells lighter than this (of the normalised posterior) are left out of the design's sums.
constexpr double kNegligibleWeight = 1e-12;
/// The design looks at every kCoarseStride-th lattice node, then at the nodes around the best.
constexpr int kCoarseStride = 4;

}  // namespace

LogisticThresholdPosterior::LogisticThresholdPosterior(const ThresholdSearchConfig& config)
    : config_(config) {
  if (!(std::isfinite(config.lower) && std::isfinite(config.upper) &&
        config.lower < config.upper)) {
    throw std::invalid_argument("threshold search: the range needs lower < upper, both finite");
  }
  if (!(config.target > 0.0 && config.target < 1.0)) {
    throw std::invalid_argument("threshold search: the target probability must be in (0, 1)");
  }
  if (!(config.confidence > 0.0 && config.confidence < 1.0)) {
    throw std::invalid_argument("threshold search: the confidence must be in (0, 1)");
  }
  const double width = config.upper - config.lower;
  logit_target_ = std::log(config.target / (1.0 - config.target));
  sign_ = config.trend == Trend::kFalling ? -1.0 : 1.0;
  step_ = width / kStepsPerWidth;
  scales_.resize(kScaleCells);
  const double log_smallest = std::log(kSmallestScale * width);
  const double log_largest = std::log(kLargestScale * width);
  for (size_t j = 0; j < kScaleCells; ++j) {
    scales_[j] = std::exp(log_smallest + (log_largest - log_smallest) * static_cast<double>(j) /
                                             static_cast<double>(kScaleCells - 1));
  }
  const size_t offsets = 2 * kCrossingNodes - 1;
  probability_.resize(offsets * kScaleCells);
  log_success_.resize(offsets * kScaleCells);
  log_failure_.resize(offsets * kScaleCells);
  for (size_t o = 0; o < offsets; ++o) {
    const double offset = (static_cast<double>(o) - kOffsetBias) * step_;
    for (size_t j = 0; j < kScaleCells; ++j) {
      const double a = logit_target_ + sign_ * offset / scales_[j];
      probability_[o * kScaleCells + j] = sigmoid(a);
      log_success_[o * kScaleCells + j] = -softplus(-a);
      log_failure_[o * kScaleCells + j] = -softplus(a);
    }
  }
  // Uniform in t and in log s: the flat log posterior.
  log_posterior_.assign(kCrossingNodes * kScaleCells, 0.0);
}

double LogisticThresholdPosterior::node_value(int i) const {
  return config_.lower + static_cast<double>(i - kMarginSteps) * step_;
}

int LogisticThresholdPosterior::node_of(double x) const {
  const double position = (x - config_.lower) / step_ + kMarginSteps;
  const double nearest = std::round(position);
  if (std::abs(position - nearest) > 1e-9 || nearest < 0 ||
      nearest > static_cast<double>(kCrossingNodes - 1)) {
    return -1;
  }
  return static_cast<int>(nearest);
}

void LogisticThresholdPosterior::add_weighted(double x, int node, double successes,
                                              double failures) {
  for (size_t i = 0; i < kCrossingNodes; ++i) {
    double* row = &log_posterior_[i * kScaleCells];
    if (node >= 0) {
      const size_t o = static_cast<size_t>(node - static_cast<int>(i) + kOffsetBias) * kScaleCells;
      for (size_t j = 0; j < kScaleCells; ++j) {
        row[j] += successes * log_success_[o + j] + failures * log_failure_[o + j];
      }
    } else {
      const double offset = x - node_value(static_cast<int>(i));
      for (size_t j = 0; j < kScaleCells; ++j) {
        const double a = logit_target_ + sign_ * offset / scales_[j];
        row[j] -= successes * softplus(-a) + failures * softplus(a);
      }
    }
  }
}

void LogisticThresholdPosterior::add(double x, size_t successes, size_t trials) {
  if (!std::isfinite(x)) throw std::invalid_argument("threshold search: a non-finite value");
  if (successes > trials) throw std::invalid_argument("threshold search: successes > trials");
  if (trials == 0) return;
  add_weighted(x, node_of(x), static_cast<double>(successes),
               static_cast<double>(trials - successes));
  trials_ += trials;
}

std::vector<double> LogisticThresholdPosterior::weights() const {
  const double peak = *std::max_element(log_posterior_.begin(), log_posterior_.end());
  std::vector<double> w(log_posterior_.size());
  double total = 0.0;
  for (size_t c = 0; c < w.size(); ++c) {
    w[c] = std::exp(log_posterior_[c] - peak);
    total += w[c];
  }
  for (double& v : w) v /= total;
  return w;
}

double LogisticThresholdPosterior::log_evidence() const {
  const double peak = *std::max_element(log_posterior_.begin(), log_posterior_.end());
  double total = 0.0;
  for (const double v : log_posterior_) total += std::exp(v - peak);
  return peak + std::log(total / static_cast<double>(log_posterior_.size()));
}

std::vector<double> LogisticThresholdPosterior::crossing_marginal(
    const std::vector<double>& w) const {
  std::vector<double> marginal(kCrossingNodes, 0.0);
  for (size_t i = 0; i < kCrossingNodes; ++i) {
    for (size_t j = 0; j < kScaleCells; ++j) marginal[i] += w[i * kScaleCells + j];
  }
  return marginal;
}

double LogisticThresholdPosterior::crossing_quantile(const std::vector<double>& marginal,
                                                     double q) const {
  // Node i's mass is spread evenly over [t_i − h/2, t_i + h/2], so the CDF is piecewise linear.
  double below = 0.0;
  for (size_t i = 0; i < kCrossingNodes; ++i) {
    if (below + marginal[i] >= q && marginal[i] > 0.0) {
      const double fraction = std::clamp((q - below) / marginal[i], 0.0, 1.0);
      return node_value(static_cast<int>(i)) + (fraction - 0.5) * step_;
    }
    below += marginal[i];
  }
  return node_value(static_cast<int>(kCrossingNodes) - 1) + 0.5 * step_;
}

ThresholdEstimate LogisticThresholdPosterior::estimate() const {
  return estimate(config_.confidence);
}

ThresholdEstimate LogisticThresholdPosterior::estimate(double confidence) const {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("threshold search: the confidence must be in (0, 1)");
  }
  const std::vector<double> marginal = crossing_marginal(weights());
  const double tail = (1.0 - confidence) / 2.0;
  ThresholdEstimate e;
  e.median = crossing_quantile(marginal, 0.5);
  e.lower = crossing_quantile(marginal, tail);
  e.upper = crossing_quantile(marginal, 1.0 - tail);
  e.below_range = e.lower < config_.lower;
  e.above_range = e.upper > config_.upper;
  e.trials = trials_;
  return e;
}

double LogisticThresholdPosterior::variance_reduction(const std::vector<double>& w,
                                                      const std::vector<size_t>& rows,
                                                      int node) const {
  // Var(t) − E[Var(t | y)] = Var(E[t | y]) = p̄(1 − p̄)(μ₁ − μ₀)², with p̄ the predicted success
  // probability and μ₁, μ₀ the posterior means of t after a success and after a failure.
  double success = 0.0, success_t = 0.0, mean_t = 0.0;
  for (const size_t i : rows) {
    const double t = node_value(static_cast<int>(i));
    const size_t o = static_cast<size_t>(node - static_cast<int>(i) + kOffsetBias) * kScaleCells;
    for (size_t j = 0; j < kScaleCells; ++j) {
      const double weight = w[i * kScaleCells + j];
      if (weight < kNegligibleWeight) continue;
      const double p = probability_[o + j];
      success += weight * p;
      success_t += weight * p * t;
      mean_t += weight * t;
    }
  }
  if (success <= 0.0 || success >= 1.0) return 0.0;
  const double mean_after_success = success_t / success;
  const double mean_after_failure = (mean_t - success_t) / (1.0 - success);
  const double gap = mean_after_success - mean_after_failure;
  return success * (1.0 - success) * gap * gap;
}

std::vector<double> LogisticThresholdPosterior::next_batch(size_t count) const {
  LogisticThresholdPosterior provisional = *this;
  const int first = kMarginSteps;
  const int last = kMarginSteps + kStepsPerWidth;
  std::vector<double> xs;
  xs.reserve(count);
  for (size_t n = 0; n < count; ++n) {
    const std::vector<double> w = provisional.weights();
    const std::vector<double> marginal = provisional.crossing_marginal(w);
    std::vector<size_t> rows;  // crossings with weight; the others add nothing to the sums
    for (size_t i = 0; i < kCrossingNodes; ++i) {
      if (marginal[i] >= kNegligibleWeight) rows.push_back(i);
    }
    int best = first;
    double best_reduction = -1.0;
    const auto consider = [&](int node) {
      const double reduction = provisional.variance_reduction(w, rows, node);
      if (reduction > best_reduction) {
        best_reduction = reduction;
        best = node;
      }
    };
    for (int node = first; node <= last; node += kCoarseStride) consider(node);
    const int coarse_best = best;
    for (int node = std::max(first, coarse_best - kCoarseStride + 1);
         node <= std::min(last, coarse_best + kCoarseStride - 1); ++node) {
      if (node != coarse_best) consider(node);
    }
    xs.push_back(node_value(best));
    double predicted = 0.0;
    for (const size_t i : rows) {
      for (size_t j = 0; j < kScaleCells; ++j) {
        predicted += w[i * kScaleCells + j] *
                     provisional.probability_at_offset(best - static_cast<int>(i), j);
      }
    }
    provisional.add_weighted(0.0, best, predicted, 1.0 - predicted);
  }
  return xs;
}

LogisticThresholdPosterior::CurvePoint LogisticThresholdPosterior::success_probability(
    double x, double confidence) const {
  const std::vector<double> w = weights();
  std::vector<std::pair<double, double>> values;  // p(x), weight
  values.reserve(w.size());
  CurvePoint point;
  point.x = x;
  for (size_t i = 0; i < kCrossingNodes; ++i) {
    const double offset = x - node_value(static_cast<int>(i));
    for (size_t j = 0; j < kScaleCells; ++j) {
      const double weight = w[i * kScaleCells + j];
      if (weight < kNegligibleWeight) continue;
      const double p = sigmoid(logit_target_ + sign_ * offset / scales_[j]);
      point.mean += weight * p;
      values.emplace_back(p, weight);
    }
  }
  std::sort(values.begin(), values.end());
  const double tail = (1.0 - confidence) / 2.0;
  double below = 0.0;
  bool have_lower = false;
  point.lower = 0.0;
  point.upper = 1.0;
  for (const auto& [p, weight] : values) {
    below += weight;
    if (!have_lower && below >= tail) {
      point.lower = p;
      have_lower = true;
    }
    if (below >= 1.0 - tail) {
      point.upper = p;
      break;
    }
  }
  return point;
}

LogisticThresholdPosterior fit_threshold(const ThresholdSearchConfig& config,
                                         const std::vector<BinaryObservation>& observations) {
  LogisticThresholdPosterior posterior(config);
  for (const BinaryObservation& o : observations) posterior.add(o.x, o.success);
  return posterior;
}

}  // namespace crawlbench::analysis
