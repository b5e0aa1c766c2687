#pragma once
/// The map filters of Kanazawa et al. 2025 §4.2.2 and its Appendix: each a small function from
/// layers to a layer. Kernel sizes are in cells and odd; a window of size k spans ±(k − 1)/2
/// cells (Appendix Eqs. 26, 27). σ is in cells.
///
/// Cells without data (NaN) and the map border: every filter uses only the cells of its window
/// that lie in the map and hold data, so nothing outside the map or unobserved is ever read as
/// height 0. A cell whose whole window has no data gets no data. The median and the Gaussians
/// therefore also fill small holes from their neighbours (a normalised convolution for the
/// Gaussians) — a choice the paper, which assumes no occlusion, does not need to make.
/// terrain_map.cpp also keeps the edge test (Eqs. 3-4) away from unobserved cells
/// (fully_observed, GridMapParams::edges_need_observed_window).

#include "perception/grid_map.hpp"

namespace crawlbench::perception {

/// Median over the k × k window (valid cells only; mean of the two middle values for an even
/// count). The paper does not give k; the default config uses 3.
LayerData median_filter(const LayerData& h, int k);

/// Appendix Eq. 26, normalised: Σ w·h / Σ w over the valid cells of the k_x × k_y window, with
/// w = exp(−(m² + n²)/(2σ²)). The printed factor 1/(2πσ²) makes the weights of a 15 × 15
/// window with σ = 5 sum to about 0.27, shrinking every height; normalising by the weights
/// actually used fixes that and handles borders and holes in one step. Computed separably
/// (numerator and denominator are both separable convolutions), which is exact.
LayerData gaussian_filter(const LayerData& h, int k_x, int k_y, double sigma_cells);

/// 1 where every map cell of the k_x × k_y window round a cell holds data, else 0 (cells
/// outside the map do not count: the map's border is not unobserved terrain).
LayerData fully_observed(const LayerData& h, int k_x, int k_y);

/// a − b (NaN where either has no data). h_d_gau of §4.2.2.
LayerData difference(const LayerData& a, const LayerData& b);

/// |a − b| (NaN where either has no data). Eq. 9.
LayerData absolute_difference(const LayerData& a, const LayerData& b);

/// 1 where h > threshold, else 0 (also where h has no data). Eqs. 4 and 10.
LayerData threshold_mask(const LayerData& h, double threshold);

/// Eq. 5: h̃ = Dilate_{k_x,k_y}(mask·h). Cells outside the mask (or without data) count as −∞,
/// not 0: with 0, any terrain below B's origin would be lifted to 0 around every edge. A cell
/// with no masked cell in its window holds −∞.
LayerData masked_dilation(const LayerData& mask, const LayerData& h, int k_x, int k_y);

/// Appendix Eq. 27: max over the k_x × k_y window of the cells in the map (separable, exact).
/// NaN cells are ignored; −∞ stays −∞.
LayerData max_filter(const LayerData& h, int k_x, int k_y);

/// Eq. 7: cellwise max(a, b) over the values with data; NaN where neither has a finite value.
LayerData max_of(const LayerData& a, const LayerData& b);

}  // namespace crawlbench::perception
