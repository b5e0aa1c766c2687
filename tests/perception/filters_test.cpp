#include "perception/filters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "core/rng.hpp"

namespace crawlbench::perception {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

LayerData grid(int n_x, int n_y, std::initializer_list<double> values_by_x_then_y) {
  LayerData h(n_x, n_y);
  auto it = values_by_x_then_y.begin();
  for (int i = 0; i < n_x; ++i)
    for (int j = 0; j < n_y; ++j) h(i, j) = *it++;
  return h;
}

TEST(MedianFilter, ThreeByThreeByHand) {
  const LayerData h = grid(3, 3, {1, 2, 3, 4, 100, 6, 7, 8, 9});
  const LayerData m = median_filter(h, 3);
  EXPECT_EQ(m(1, 1), 6);    // 1 2 3 4 [6] 7 8 9 100
  EXPECT_EQ(m(0, 0), 3);    // window {1, 2, 4, 100}: mean of 2 and 4
  EXPECT_EQ(m(2, 2), 8.5);  // {100, 6, 8, 9}: mean of 8 and 9
}

TEST(MedianFilter, IgnoresCellsWithoutDataAndFillsHoles) {
  LayerData h = grid(3, 3, {1, 2, 3, 4, kNoData, 6, 7, 8, 9});
  const LayerData m = median_filter(h, 3);
  EXPECT_EQ(m(1, 1), 5);  // {1 2 3 4 6 7 8 9}: mean of 4 and 6
  const LayerData empty = LayerData::Constant(3, 3, kNoData);
  EXPECT_TRUE(median_filter(empty, 3).isNaN().all());
}

TEST(GaussianFilter, NormalisedWeightsByHand) {
  LayerData h = LayerData::Zero(5, 5);
  h(2, 2) = 1.0;
  const LayerData g = gaussian_filter(h, 3, 3, 1.0);
  // Σ w over a full 3 x 3 window, σ = 1: 1 + 4 e^{-1/2} + 4 e^{-1} = 4.8976404.
  const double sum = 1 + 4 * std::exp(-0.5) + 4 * std::exp(-1.0);
  EXPECT_NEAR(sum, 4.8976404, 1e-7);
  EXPECT_NEAR(g(2, 2), 1 / sum, 1e-12);               // 0.2041799
  EXPECT_NEAR(g(1, 2), std::exp(-0.5) / sum, 1e-12);  // 0.1238414
  EXPECT_NEAR(g(1, 1), std::exp(-1.0) / sum, 1e-12);  // 0.0751136
  EXPECT_NEAR(g(0, 0), 0.0, 1e-15);
}

TEST(GaussianFilter, KeepsAConstantAtTheBorderAndAcrossHoles) {
  // The printed Appendix formula (1/(2πσ²), no renormalisation) would give 0.27·c here.
  LayerData h = LayerData::Constant(9, 7, 0.3);
  h(4, 3) = kNoData;
  h(0, 0) = kNoData;
  const LayerData g = gaussian_filter(h, 15, 15, 5.0);
  EXPECT_NEAR((g - 0.3).abs().maxCoeff(), 0.0, 1e-12);
}

TEST(GaussianFilter, SeparableEqualsDirectNormalisedSum) {
  LayerData h(6, 5);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j) h(i, j) = std::sin(i * 1.3 + j * 0.7);
  h(2, 3) = kNoData;
  const LayerData g = gaussian_filter(h, 5, 3, 1.5);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 5; ++j) {
      double num = 0, den = 0;
      for (int m = -2; m <= 2; ++m)
        for (int n = -1; n <= 1; ++n) {
          if (i + m < 0 || i + m >= 6 || j + n < 0 || j + n >= 5) continue;
          const double v = h(i + m, j + n);
          if (std::isnan(v)) continue;
          const double w = std::exp(-(m * m + n * n) / (2 * 1.5 * 1.5));
          num += w * v;
          den += w;
        }
      EXPECT_NEAR(g(i, j), num / den, 1e-12) << i << "," << j;
    }
  }
}

// The filters below compare with a loop over every cell of every window, written as plainly as
// the definitions, to the last bit: the fast forms change the order of work, never the result.

bool same_bits(const LayerData& a, const LayerData& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

/// Heights with holes (NaN) and, where asked, −∞ cells (as masked_dilation() passes).
LayerData random_layer(core::Rng& rng, int n_x, int n_y, double holes, double minus_inf = 0.0) {
  LayerData h(n_x, n_y);
  for (Eigen::Index k = 0; k < h.size(); ++k) {
    const double u = rng.uniform();
    h.data()[k] = u < holes ? kNoData : u < holes + minus_inf ? -kInf : rng.uniform(-0.4, 0.4);
  }
  return h;
}

/// Every (n_x, n_y, holes) the comparisons run over: maps smaller than the windows, a hole here
/// and there, mostly holes, none.
struct LayerCase {
  int n_x, n_y;
  double holes;
};
const LayerCase kLayerCases[] = {{41, 21, 0.0}, {41, 21, 0.1}, {41, 21, 0.9}, {7, 3, 0.3},
                                 {1, 1, 0.0},   {2, 9, 0.5},   {30, 1, 0.2}};

TEST(MaxFilter, SameAsComparingEveryCellOfTheWindow) {
  core::Rng rng(3);
  for (const LayerCase& c : kLayerCases) {
    const LayerData h = random_layer(rng, c.n_x, c.n_y, c.holes, 0.2);
    for (const auto& [k_x, k_y] : {std::pair{1, 1}, {3, 5}, {13, 9}, {15, 15}, {45, 3}}) {
      LayerData reference(c.n_x, c.n_y);
      for (int i = 0; i < c.n_x; ++i) {
        for (int j = 0; j < c.n_y; ++j) {
          double best = -kInf;
          bool any = false;
          for (int di = -k_x / 2; di <= k_x / 2; ++di) {
            for (int dj = -k_y / 2; dj <= k_y / 2; ++dj) {
              if (i + di < 0 || i + di >= c.n_x || j + dj < 0 || j + dj >= c.n_y) continue;
              const double v = h(i + di, j + dj);
              if (std::isnan(v)) continue;
              any = true;
              best = std::max(best, v);
            }
          }
          reference(i, j) = any ? best : kNoData;
        }
      }
      EXPECT_TRUE(same_bits(max_filter(h, k_x, k_y), reference))
          << c.n_x << "x" << c.n_y << " holes " << c.holes << " kernel " << k_x << "x" << k_y;
    }
  }
}

TEST(MedianFilter, SameAsSortingEveryWindow) {
  core::Rng rng(4);
  for (const LayerCase& c : kLayerCases) {
    LayerData h = random_layer(rng, c.n_x, c.n_y, c.holes);
    // Ties: a few values repeat.
    for (Eigen::Index k = 0; k < h.size(); k += 7)
      h.data()[k] = std::isnan(h.data()[k]) ? kNoData : 0.125;
    for (int k : {1, 3, 5, 7}) {
      LayerData reference(c.n_x, c.n_y);
      for (int i = 0; i < c.n_x; ++i) {
        for (int j = 0; j < c.n_y; ++j) {
          std::vector<double> window;
          for (int di = -k / 2; di <= k / 2; ++di) {
            for (int dj = -k / 2; dj <= k / 2; ++dj) {
              if (i + di < 0 || i + di >= c.n_x || j + dj < 0 || j + dj >= c.n_y) continue;
              if (std::isfinite(h(i + di, j + dj))) window.push_back(h(i + di, j + dj));
            }
          }
          std::sort(window.begin(), window.end());
          const size_t n = window.size();
          reference(i, j) = n == 0       ? kNoData
                            : n % 2 == 1 ? window[n / 2]
                                         : 0.5 * (window[n / 2] + window[n / 2 - 1]);
        }
      }
      EXPECT_TRUE(same_bits(median_filter(h, k), reference))
          << c.n_x << "x" << c.n_y << " holes " << c.holes << " kernel " << k;
    }
  }
}

TEST(GaussianFilter, SameAsSummingEveryWindowAlongEachAxis) {
  // The separable form: a sum along x over each window, in the window's order, then one
  // along y over those, for the values and the weights of the cells with data alike.
  core::Rng rng(5);
  for (const LayerCase& c : kLayerCases) {
    const LayerData h = random_layer(rng, c.n_x, c.n_y, c.holes);
    for (const auto& [k_x, k_y, sigma] :
         {std::tuple{15, 15, 5.0}, {7, 7, 5.0}, {25, 25, 5.0}, {5, 3, 1.5}, {1, 9, 2.0}}) {
      auto weights = [](int k, double s) {
        std::vector<double> w;
        for (int m = -k / 2; m <= k / 2; ++m) w.push_back(std::exp(-(m * m) / (2.0 * s * s)));
        return w;
      };
      const std::vector<double> w_x = weights(k_x, sigma), w_y = weights(k_y, sigma);
      auto along = [&](const LayerData& in, const std::vector<double>& w, bool x) {
        LayerData out(c.n_x, c.n_y);
        const int half = static_cast<int>(w.size()) / 2;
        for (int i = 0; i < c.n_x; ++i) {
          for (int j = 0; j < c.n_y; ++j) {
            double sum = 0.0;
            for (int m = -half; m <= half; ++m) {
              const int ii = x ? i + m : i, jj = x ? j : j + m;
              if (ii < 0 || ii >= c.n_x || jj < 0 || jj >= c.n_y) continue;
              sum += w[static_cast<size_t>(m + half)] * in(ii, jj);
            }
            out(i, j) = sum;
          }
        }
        return out;
      };
      const LayerData valid = h.isFinite().cast<double>();
      const LayerData values = h.isFinite().select(h, 0.0);
      const LayerData numerator = along(along(values, w_x, true), w_y, false);
      const LayerData denominator = along(along(valid, w_x, true), w_y, false);
      const LayerData reference = (denominator > 0.0).select(numerator / denominator, kNoData);
      EXPECT_TRUE(same_bits(gaussian_filter(h, k_x, k_y, sigma), reference))
          << c.n_x << "x" << c.n_y << " holes " << c.holes << " kernel " << k_x << "x" << k_y;
    }
  }
}

TEST(ThresholdMask, StrictlyAboveAndNoDataIsZero) {
  const LayerData m = threshold_mask(grid(1, 4, {0.01, 0.03, 0.031, kNoData}), 0.03);
  EXPECT_EQ(m(0, 0), 0);
  EXPECT_EQ(m(0, 1), 0);
  EXPECT_EQ(m(0, 2), 1);
  EXPECT_EQ(m(0, 3), 0);
}

TEST(Differences, PropagateNoData) {
  const LayerData a = grid(1, 3, {0.5, kNoData, 0.1});
  const LayerData b = grid(1, 3, {0.2, 0.0, 0.4});
  const LayerData d = difference(a, b);
  const LayerData ad = absolute_difference(a, b);
  EXPECT_NEAR(d(0, 0), 0.3, 1e-15);
  EXPECT_TRUE(std::isnan(d(0, 1)));
  EXPECT_NEAR(ad(0, 2), 0.3, 1e-15);
  EXPECT_NEAR(d(0, 2), -0.3, 1e-15);
}

// Eq. 5 and Eq. 7 on a 1-D profile: a step from −0.3 to −0.1 (terrain below B's origin, where
// a 0 outside the mask would wrongly lift everything around the edge to 0).
TEST(MaskedDilation, MinusInfinityOutsideTheMask) {
  const LayerData h_med = grid(7, 1, {-0.3, -0.3, -0.3, -0.1, -0.1, -0.1, -0.1});
  const LayerData mask = grid(7, 1, {0, 0, 0, 1, 1, 0, 0});
  const LayerData tilde = masked_dilation(mask, h_med, 3, 1);
  const double expected_tilde[7] = {-kInf, -kInf, -0.1, -0.1, -0.1, -0.1, -kInf};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(tilde(i, 0), expected_tilde[i]) << i;
  const LayerData dil = max_of(tilde, h_med);
  const double expected_dil[7] = {-0.3, -0.3, -0.1, -0.1, -0.1, -0.1, -0.1};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(dil(i, 0), expected_dil[i]) << i;
}

TEST(MaxFilter, TwoDimensionalWindowClippedAtBorder) {
  LayerData h = LayerData::Zero(5, 5);
  h(0, 4) = 2.0;
  h(3, 1) = kNoData;
  const LayerData m = max_filter(h, 3, 5);  // ±1 in x, ±2 in y
  EXPECT_EQ(m(1, 2), 2.0);
  EXPECT_EQ(m(1, 1), 0.0);  // y reaches 3 only
  EXPECT_EQ(m(2, 4), 0.0);  // x reaches 1 only
  EXPECT_EQ(m(3, 1), 0.0);  // a hole takes its neighbours' max
}

TEST(FullyObserved, ZeroWithinHalfAWindowOfAnUnobservedCellAndNotAtTheBorder) {
  LayerData h = LayerData::Constant(6, 5, 0.3);
  h(1, 1) = kNoData;
  const LayerData f = fully_observed(h, 3, 3);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 5; ++j) {
      const bool near = std::abs(i - 1) <= 1 && std::abs(j - 1) <= 1;
      EXPECT_EQ(f(i, j), near ? 0.0 : 1.0) << i << "," << j;
    }
  }
  // A 5 x 1 window reaches two cells along x only.
  const LayerData g = fully_observed(h, 5, 1);
  EXPECT_EQ(g(3, 1), 0.0);
  EXPECT_EQ(g(4, 1), 1.0);
  EXPECT_EQ(g(0, 2), 1.0);
  // Everything observed: 1 everywhere, the border included.
  EXPECT_EQ(fully_observed(LayerData::Zero(4, 4), 5, 5).minCoeff(), 1.0);
}

TEST(MaxOf, TakesWhicheverHasData) {
  const LayerData a = grid(1, 4, {1.0, -kInf, kNoData, kNoData});
  const LayerData b = grid(1, 4, {2.0, 0.5, 0.7, kNoData});
  const LayerData m = max_of(a, b);
  EXPECT_EQ(m(0, 0), 2.0);
  EXPECT_EQ(m(0, 1), 0.5);
  EXPECT_EQ(m(0, 2), 0.7);
  EXPECT_TRUE(std::isnan(m(0, 3)));
}

}  // namespace
}  // namespace crawlbench::perception
