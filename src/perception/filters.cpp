#include "perception/filters.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace crawlbench::perception {

namespace {

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

/// Weighted sums along x (axis 0) or y (axis 1) over ±half cells, clipped at the border, of two
/// layers at once (a normalised filter's values and weights). Every cell adds its terms in the
/// order of m, from −half up, starting from 0 (as a loop over the window would), so the sums
/// are the same to the last bit; the loop over m runs outside the loop over cells, which then
/// reads and writes contiguous memory.
void convolve_axis(const LayerData& in_a, const LayerData& in_b, const std::vector<double>& weights,
                   int axis, LayerData& out_a, LayerData& out_b) {
  const int half = static_cast<int>(weights.size() / 2);
  const int n_x = static_cast<int>(in_a.rows());
  const int n_y = static_cast<int>(in_a.cols());
  out_a = LayerData::Zero(n_x, n_y);
  out_b = LayerData::Zero(n_x, n_y);
  for (int j = 0; j < n_y; ++j) {
    double* to_a = &out_a(0, j);
    double* to_b = &out_b(0, j);
    for (int m = -half; m <= half; ++m) {
      const double w = weights[static_cast<size_t>(m + half)];
      // Cell (i, j) takes in(i + m, j) where 0 <= i + m < n_x (axis 0), or in(i, j + m).
      int i_lo = 0, i_hi = n_x;
      const double *from_a, *from_b;
      if (axis == 0) {
        i_lo = std::max(0, -m);
        i_hi = std::min(n_x, n_x - m);
        from_a = &in_a(0, j) + m;
        from_b = &in_b(0, j) + m;
      } else {
        if (j + m < 0 || j + m >= n_y) continue;
        from_a = &in_a(0, j + m);
        from_b = &in_b(0, j + m);
      }
      for (int i = i_lo; i < i_hi; ++i) {
        to_a[i] += w * from_a[i];
        to_b[i] += w * from_b[i];
      }
    }
  }
}

std::vector<double> gaussian_weights(int k, double sigma) {
  std::vector<double> w(k);
  const int half = k / 2;
  for (int m = -half; m <= half; ++m) w[m + half] = std::exp(-(m * m) / (2.0 * sigma * sigma));
  return w;
}

/// Max along one axis over ±half cells, ignoring NaN; NaN where the window holds nothing else.
/// A sliding window in the form of van Herk and Gil–Werman (maxima of blocks of 2·half+1 cells
/// from either end): three comparisons a cell whatever the window. A maximum is exact, so this
/// equals comparing every cell of the window.
LayerData max_axis(const LayerData& in, int half, int axis) {
  const int n_x = static_cast<int>(in.rows());
  const int n_y = static_cast<int>(in.cols());
  const int n = axis == 0 ? n_x : n_y;  // cells along the axis
  const int lines = axis == 0 ? n_y : n_x;
  const Eigen::Index step = axis == 0 ? 1 : n_x;
  const int block = 2 * half + 1;
  LayerData out(n_x, n_y);
  // Per line: NaN read as −∞, with a count of the cells that hold a value.
  std::vector<double> value(static_cast<size_t>(n)), from_start(value.size()),
      from_end(value.size());
  std::vector<int> valid_before(value.size() + 1), block_start(value.size());
  for (int c = 0; c < n; ++c) block_start[static_cast<size_t>(c)] = c - c % block;
  for (int line = 0; line < lines; ++line) {
    const double* first = axis == 0 ? &in(0, line) : &in(line, 0);
    double* out_first = axis == 0 ? &out(0, line) : &out(line, 0);
    valid_before[0] = 0;
    for (size_t k = 0; k < value.size(); ++k) {
      const double v = first[static_cast<Eigen::Index>(k) * step];
      const bool valid = !std::isnan(v);
      value[k] = valid ? v : kMinusInf;
      valid_before[k + 1] = valid_before[k] + valid;
      from_start[k] =
          block_start[k] == static_cast<int>(k) ? value[k] : std::max(from_start[k - 1], value[k]);
    }
    for (size_t k = value.size(); k-- > 0;) {
      const bool last_of_block =
          k + 1 == value.size() || block_start[k + 1] == static_cast<int>(k) + 1;
      from_end[k] = last_of_block ? value[k] : std::max(from_end[k + 1], value[k]);
    }
    for (int c = 0; c < n; ++c) {
      const size_t lo = static_cast<size_t>(std::max(0, c - half));
      const size_t hi = static_cast<size_t>(std::min(n - 1, c + half));
      // A window of at most `block` cells lies in one block, starting at its first cell or
      // ending at its last (or at the line's end), or spans two blocks.
      double best;
      if (block_start[lo] != block_start[hi]) {
        best = std::max(from_end[lo], from_start[hi]);
      } else {
        best = block_start[lo] == static_cast<int>(lo) ? from_start[hi] : from_end[lo];
      }
      const bool any = valid_before[hi + 1] > valid_before[lo];
      out_first[static_cast<Eigen::Index>(c) * step] = any ? best : kNoData;
    }
  }
  return out;
}

/// Orders a pair: the smaller first.
void order(double& a, double& b) {
  const double lo = std::min(a, b), hi = std::max(a, b);
  a = lo;
  b = hi;
}

/// The middle one of nine values, by the 19 exchanges of Paeth's median network (without the
/// branches of a sort; checked against sorting for every order of nine values).
double median_of_nine(double* p) {
  order(p[1], p[2]), order(p[4], p[5]), order(p[7], p[8]), order(p[0], p[1]);
  order(p[3], p[4]), order(p[6], p[7]), order(p[1], p[2]), order(p[4], p[5]);
  order(p[7], p[8]), order(p[0], p[3]), order(p[5], p[8]), order(p[4], p[7]);
  order(p[3], p[6]), order(p[1], p[4]), order(p[2], p[5]), order(p[4], p[7]);
  order(p[4], p[2]), order(p[6], p[4]), order(p[4], p[2]);
  return p[4];
}

}  // namespace

LayerData median_filter(const LayerData& h, int k) {
  assert(k >= 1 && k % 2 == 1);
  const int half = k / 2;
  const int n_x = static_cast<int>(h.rows());
  const int n_y = static_cast<int>(h.cols());
  LayerData out(n_x, n_y);
  std::vector<double> window(static_cast<size_t>(k) * k);
  for (int j = 0; j < n_y; ++j) {
    const int dj_lo = std::max(-half, -j), dj_hi = std::min(half, n_y - 1 - j);
    for (int i = 0; i < n_x; ++i) {
      const int di_lo = std::max(-half, -i), di_hi = std::min(half, n_x - 1 - i);
      size_t count = 0;
      for (int dj = dj_lo; dj <= dj_hi; ++dj) {
        const double* column = &h(i, j + dj);
        for (int di = di_lo; di <= di_hi; ++di) {
          const double v = column[di];
          if (std::isfinite(v)) window[count++] = v;
        }
      }
      if (count == 0) {
        out(i, j) = kNoData;
        continue;
      }
      // The middle value (and the one below it) of the sorted window; a window of a few cells
      // is sorted faster by insertion than selected by nth_element.
      const size_t mid = count / 2;
      double lower, value;
      if (count == 9) {  // a full 3 × 3 window: most cells
        out(i, j) = median_of_nine(window.data());
        continue;
      }
      if (count <= 25) {
        for (size_t a = 1; a < count; ++a) {
          const double key = window[a];
          size_t hole = a;
          for (; hole > 0 && window[hole - 1] > key; --hole) window[hole] = window[hole - 1];
          window[hole] = key;
        }
        value = window[mid];
        lower = mid > 0 ? window[mid - 1] : value;
      } else {
        const auto end = window.begin() + static_cast<std::ptrdiff_t>(count);
        std::nth_element(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(mid), end);
        value = window[mid];
        lower = mid > 0 ? *std::max_element(window.begin(),
                                            window.begin() + static_cast<std::ptrdiff_t>(mid))
                        : value;
      }
      if (count % 2 == 0) value = 0.5 * (value + lower);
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
  LayerData numerator_x, denominator_x, numerator, denominator;
  convolve_axis(value_in, weight_in, wx, 0, numerator_x, denominator_x);
  convolve_axis(numerator_x, denominator_x, wy, 1, numerator, denominator);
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
