#pragma once
/// A success probability that changes monotonically with one parameter (a step height, an
/// approach angle), learnt from trials: a two-parameter logistic curve with a grid posterior,
/// the parameter value where it crosses a target probability with its credible interval, and
/// where to place the next trials to narrow that interval. Pure functions on plain numbers.
/// `crawlbench frontier` (src/study/frontier.hpp) runs the search; the method and why its
/// intervals hold are in src/analysis/README.md, "Success thresholds".

#include <cstddef>
#include <vector>

namespace crawlbench::analysis {

/// Whether success becomes less likely (a higher step) or more likely (more friction) as the
/// parameter grows.
enum class Trend { kFalling, kRising };

struct ThresholdSearchConfig {
  double lower = 0.0;        ///< the searched range of the parameter, lower < upper
  double upper = 1.0;        ///< (trials are placed only inside it)
  double target = 0.9;       ///< the success probability P whose crossing is sought, in (0, 1)
  double confidence = 0.95;  ///< two-sided level of the interval, in (0, 1)
  Trend trend = Trend::kFalling;
};

/// The level of each of `searches` intervals so that all of them hold together with
/// `confidence` (a band over a contour's slices): 1 - (1 - confidence) / searches, Bonferroni's
/// bound, which needs nothing about how the searches' errors relate.
constexpr double simultaneous_level(double confidence, size_t searches) {
  return 1.0 - (1.0 - confidence) / static_cast<double>(searches < 1 ? 1 : searches);
}

/// Where the success probability crosses the target.
struct ThresholdEstimate {
  double median = 0.0;  ///< posterior median of the crossing
  double lower = 0.0;   ///< equal-tailed credible interval at the configured confidence
  double upper = 0.0;
  /// The interval reaches past the searched range: the crossing may lie outside it (the
  /// posterior covers a quarter of the range beyond each end, where no trial is placed).
  bool below_range = false;
  bool above_range = false;
  size_t trials = 0;  ///< observations behind the estimate
};

/// The posterior of p(x) = σ(logit P ∓ (x − t)/s) over the crossing t and the transition scale
/// s > 0 (the sign is the trend: − for falling), on a fixed grid: t uniform on a lattice of
/// 1/256 of the range's width, spanning the range widened by a quarter of its width each side;
/// s log-uniform from 1/1000 of the width to the width. Observations are binomial; their order
/// does not matter. Trials are placed on the lattice inside the range.
class LogisticThresholdPosterior {
 public:
  explicit LogisticThresholdPosterior(const ThresholdSearchConfig& config);

  /// Adds `successes` of `trials` at parameter value x (any finite x).
  void add(double x, size_t successes, size_t trials = 1);
  void add(double x, bool success) { add(x, success ? 1 : 0, 1); }

  ThresholdEstimate estimate() const;
  /// The same at another confidence in (0, 1) (the posterior does not depend on it).
  ThresholdEstimate estimate(double confidence) const;

  /// The next `count` trials' parameter values, lattice points inside the range. Each is the
  /// point where one more trial most reduces the expected posterior variance of the crossing
  /// (one-step look-ahead over both outcomes); within a batch each pick is followed by a
  /// provisional update with the predicted success probability as a fractional outcome, so
  /// the next pick accounts for it. Deterministic: a function of the observations only.
  std::vector<double> next_batch(size_t count) const;

  /// Posterior mean of p(x) and its equal-tailed credible interval at `confidence`.
  struct CurvePoint {
    double x = 0.0;
    double mean = 0.0;
    double lower = 0.0;
    double upper = 1.0;
  };
  CurvePoint success_probability(double x, double confidence) const;

  /// log of the marginal likelihood of the observations (the prior-weighted mean of the
  /// likelihood over the grid): compares the two trends on the same data.
  double log_evidence() const;

  const ThresholdSearchConfig& config() const { return config_; }
  size_t trials() const { return trials_; }

  /// Lattice steps per range width, and beyond each end of the range.
  static constexpr int kStepsPerWidth = 256;
  static constexpr int kMarginSteps = 64;
  static constexpr size_t kCrossingNodes = kStepsPerWidth + 2 * kMarginSteps + 1;
  static constexpr size_t kScaleCells = 41;

 private:
  double node_value(int i) const;
  /// The lattice node at x, or -1 when x is not on one.
  int node_of(double x) const;
  /// Adds a possibly fractional outcome at lattice node `node` (or off the lattice at x).
  void add_weighted(double x, int node, double successes, double failures);
  /// Normalised posterior weights, crossing-major.
  std::vector<double> weights() const;
  /// The marginal posterior of the crossing, per node.
  std::vector<double> crossing_marginal(const std::vector<double>& weights) const;
  /// The crossing's quantile q in [0, 1]: each node's mass spread over its cell.
  double crossing_quantile(const std::vector<double>& marginal, double q) const;
  /// Expected posterior variance reduction of the crossing from one trial at node `node`,
  /// summed over the crossing nodes `rows` (those with weight).
  double variance_reduction(const std::vector<double>& weights, const std::vector<size_t>& rows,
                            int node) const;
  double probability_at_offset(int offset, size_t scale) const {
    return probability_[static_cast<size_t>(offset + kOffsetBias) * kScaleCells + scale];
  }

  static constexpr int kOffsetBias = static_cast<int>(kCrossingNodes) - 1;

  ThresholdSearchConfig config_;
  double logit_target_ = 0.0;
  double sign_ = -1.0;
  double step_ = 0.0;  ///< lattice spacing
  std::vector<double> scales_;
  /// p, log p and log(1 − p) at every lattice offset (trial node − crossing node) and scale.
  std::vector<double> probability_, log_success_, log_failure_;
  std::vector<double> log_posterior_;  ///< unnormalised, crossing-major
  size_t trials_ = 0;
};

/// The same posterior fitted to `observations` at once.
struct BinaryObservation {
  double x = 0.0;
  bool success = false;
};
LogisticThresholdPosterior fit_threshold(const ThresholdSearchConfig& config,
                                         const std::vector<BinaryObservation>& observations);

}  // namespace crawlbench::analysis
