#include "perception/filters.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace crawlbench::perception {

namespace {

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

/// Weighted sum along x (axis 0) or y (axis 1) over ±half cells, clipped at the border.
LayerData convolve_axis(const LayerData& in, const std::vector<double>& weights, int axis) {
  const int half = static_cast<int>(weights.size() / 2);
  const int n_x = static_cast<int>(in.rows());
  const int n_y = static_cast<int>(in.cols());
  LayerData out = LayerData::Zero(n_x, n_y);
  for (int j = 0; j < n_y; ++j) {
    for (int i = 0; i < n_x; ++i) {
      double sum = 0.0;
      const int c = axis == 0 ? i : j;
      const int n = axis == 0 ? n_x : n_y;
      const int lo = std::max(-half, -c);
      const int hi = std::min(half, n - 1 - c);
      for (int m = lo; m <= hi; ++m) {
        sum += weights[m + half] * (axis == 0 ? in(i + m, j) : in(i, j + m));
      }
      out(i, j) = sum;
    }
  }
  return out;
}

std::vector<double> gaussian_weights(int k, double sigma) {
  std::vector<double> w(k);
  const int half = k / 2;
  for (int m = -half; m <= half; ++m) w[m + half] = std::exp(-(m * m) / (2.0 * sigma * sigma));
  return w;
}

/// Max along one axis over ±half cells, ignoring NaN (which compares false).
LayerData max_axis(const LayerData& in, int half, int axis) {
  const int n_x = static_cast<int>(in.rows());
  const int n_y = static_cast<int>(in.cols());
  LayerData out(n_x, n_y);
  for (int j = 0; j < n_y; ++j) {
    for (int i = 0; i < n_x; ++i) {
      double best = kMinusInf;
      bool any = false;
      const int c = axis == 0 ? i : j;
      const int n = axis == 0 ? n_x : n_y;
      const int lo = std::max(-half, -c);
      const int hi = std::min(half, n - 1 - c);
      for (int m = lo; m <= hi; ++m) {
        const double v = axis == 0 ? in(i + m, j) : in(i, j + m);
        if (std::isnan(v)) continue;
        any = true;
        best = std::max(best, v);
      }
      out(i, j) = any ? best : kNoData;
    }
  }
  return out;
}

}  // namespace

LayerData median_filter(const LayerData& h, int k) {
  assert(k >= 1 && k % 2 == 1);
  const int half = k / 2;
  const int n_x = static_cast<int>(h.rows());
  const int n_y = static_cast<int>(h.cols());
  LayerData out(n_x, n_y);
  std::vector<double> window;
  window.reserve(static_cast<size_t>(k) * k);
  for (int j = 0; j < n_y; ++j) {
    for (int i = 0; i < n_x; ++i) {
      window.clear();
      for (int dj = std::max(-half, -j); dj <= std::min(half, n_y - 1 - j); ++dj) {
        for (int di = std::max(-half, -i); di <= std::min(half, n_x - 1 - i); ++di) {
          const double v = h(i + di, j + dj);
          if (std::isfinite(v)) window.push_back(v);
        }
      }
      if (window.empty()) {
        out(i, j) = kNoData;
        continue;
      }
      const size_t mid = window.size() / 2;
      std::nth_element(window.begin(), window.begin() + mid, window.end());
      double value = window[mid];
      if (window.size() % 2 == 0) {
        const double lower = *std::max_element(window.begin(), window.begin() + mid);
        value = 0.5 * (value + lower);
      }
      out(i, j) = value;
    }
  }
  return out;
}

LayerData gaussian_filter(const LayerData& h, int k_x, int k_y, double sigma_cells) {
  assert(k_x >= 1 && k_x % 2 == 1 && k_y >= 1 && k_y % 2 == 1 && sigma_cells > 0);
  const auto valid = h.isFinite();
  const LayerData weight_in = valid.cast<double>();
  const LayerData value_in = valid.select(h, 0.0);
  const std::vector<double> wx = gaussian_weights(k_x, sigma_cells);
  const std::vector<double> wy = gaussian_weights(k_y, sigma_cells);
  const LayerData numerator = convolve_axis(convolve_axis(value_in, wx, 0), wy, 1);
  const LayerData denominator = convolve_axis(convolve_axis(weight_in, wx, 0), wy, 1);
  // The smallest weight in a window is exp(−(k−1)²/(4σ²)) > 0, so a positive denominator
  // means at least one valid cell; round-off cannot make an empty window look valid.
  return (denominator > 0.0).select(numerator / denominator, kNoData);
}

LayerData fully_observed(const LayerData& h, int k_x, int k_y) {
  const LayerData unobserved = (!h.isFinite()).cast<double>();
  return (max_filter(unobserved, k_x, k_y) == 0.0).cast<double>();
}

LayerData difference(const LayerData& a, const LayerData& b) {
  return (a.isFinite() && b.isFinite()).select(a - b, kNoData);
}

LayerData absolute_difference(const LayerData& a, const LayerData& b) {
  return (a.isFinite() && b.isFinite()).select((a - b).abs(), kNoData);
}

LayerData threshold_mask(const LayerData& h, double threshold) {
  // NaN > threshold is false: no data is not masked.
  return (h > threshold).cast<double>();
}

LayerData max_filter(const LayerData& h, int k_x, int k_y) {
  assert(k_x >= 1 && k_x % 2 == 1 && k_y >= 1 && k_y % 2 == 1);
  return max_axis(max_axis(h, k_x / 2, 0), k_y / 2, 1);
}

LayerData masked_dilation(const LayerData& mask, const LayerData& h, int k_x, int k_y) {
  const LayerData masked = (mask > 0.5 && h.isFinite()).select(h, kMinusInf);
  return max_filter(masked, k_x, k_y);
}

LayerData max_of(const LayerData& a, const LayerData& b) {
  const auto fa = a.isFinite();
  const auto fb = b.isFinite();
  LayerData out = (fa && fb).select(a.max(b), kNoData);
  out = (fa && !fb).select(a, out);
  out = (!fa && fb).select(b, out);
  return out;
}

}  // namespace crawlbench::perception
