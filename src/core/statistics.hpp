#pragma once
/// Statistics of a batch of trials: binomial intervals, demonstrated reliability, percentiles,
/// RMS and binning of results by a parameter. Pure functions on plain numbers, no I/O.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace crawlbench::core {

/// A two-sided interval [lower, upper] of a proportion, both in [0, 1].
struct Interval {
  double lower = 0.0;
  double upper = 1.0;
};

/// The standard normal quantile z with P(Z <= z) = p, for p in (0, 1) (Boost.Math).
double normal_quantile(double p);

/// Wilson score interval of k successes in n trials at two-sided confidence `confidence`
/// (0.95 gives z = 1.95996). Wilson, JASA 22 (1927). n = 0 gives [0, 1]: no evidence.
Interval wilson_interval(size_t successes, size_t trials, double confidence = 0.95);

/// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1] (Boost.Math's ibeta).
double incomplete_beta(double a, double b, double x);

/// The reliability demonstrated at one-sided confidence C by n trials with f failures: the
/// exact (Clopper–Pearson) lower confidence bound R_L of the success probability, i.e. the
/// R for which P(at most f failures | R) = 1 − C. With f = 0 it is (1 − C)^(1/n) (the
/// "success run" formula). This is how the NIST/ASTM E54.09 response-robot test methods state
/// results: "reliability R_L demonstrated at confidence C". n = 0 gives 0. (Boost.Math's
/// ibeta_inv solves I_R(n − f, f + 1) = 1 − C.)
double demonstrated_reliability(size_t trials, size_t failures, double confidence);

/// The p-th percentile (p in [0, 100]) of `values`, by linear interpolation between closest
/// ranks: with x sorted and h = (n − 1)·p/100, x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋]).
/// This is Hyndman & Fan's definition 7 (numpy's and R's default). Empty input: nullopt.
std::optional<double> percentile(std::span<const double> values, double p);

/// sqrt(mean(x²)); empty input: nullopt.
std::optional<double> rms(std::span<const double> values);

/// Arithmetic mean; empty input: nullopt.
std::optional<double> mean(std::span<const double> values);

/// One bin of a parameter: the values of the parameter it holds and the indices of the trials.
struct Bin {
  std::string label;            ///< "0.2" for a distinct value, "[0.1, 0.2)" for a range
  std::optional<double> lower;  ///< numeric bins: inclusive lower edge
  std::optional<double> upper;  ///< numeric bins: upper edge (inclusive for the last bin only)
  std::vector<size_t> members;  ///< indices into the input, ascending
};

/// Bins numeric values of a parameter: one bin per distinct value when there are at most
/// `max_distinct` of them (grids, int, choice), else `bin_count` equal-width bins over
/// [min, max], the last one closed. Bins without members are kept, so a table shows gaps.
std::vector<Bin> bin_numeric(std::span<const double> values, size_t bin_count = 5,
                             size_t max_distinct = 10);

/// Bins continuous draws by quantile: the values sorted and cut into min(bin_count, n /
/// min_per_bin) bins of equal count (the first ones one larger when n does not divide), each
/// with at least min_per_bin members (one bin for fewer values). Edges are member values: a bin
/// holds [its smallest, the next bin's smallest), the last one closed.
std::vector<Bin> bin_by_quantile(std::span<const double> values, size_t bin_count = 5,
                                 size_t min_per_bin = 5);

/// Bins categorical values: one bin per distinct value, in order of first appearance.
std::vector<Bin> bin_categorical(std::span<const std::string> values);

}  // namespace crawlbench::core
