#pragma once
/// Terrain processing of Kanazawa et al. 2025 §4.2: from a point cloud in R and the IMU's roll
/// and pitch to the GridMap with every layer of Fig. 5, all in frame B.

#include "core/config_reader.hpp"
#include "core/point_cloud.hpp"
#include "perception/grid_map.hpp"
#include "perception/point_processing.hpp"

namespace crawlbench::perception {

/// The 2.5D map and its filters (Table 1, "GridMap"), plus the choices the paper leaves open.
struct GridMapParams {
  double half_length_x_m = 0.8;  ///< l_x: the map spans ±l_x in x of frame B, m, > 0
  double half_width_y_m = 0.4;   ///< l_y: the map spans ±l_y in y of frame B, m, > 0
  double resolution_m = 0.04;    ///< α: cell size, m, in (0, 1]
  double crop_radius_m = 1.2;    ///< d_max: points farther in the XY plane are dropped, m, > 0
  double voxel_size_m = 0.02;    ///< voxel edge (not in the paper), m, >= 0; 0 disables
  int median_kernel = 3;         ///< h_med window (not in the paper), cells, odd, >= 1
  int gauss_k2 = 7;              ///< k_2: h_gau2 kernel k_2, h_gau1 2·k_2+1 (Eqs. 2-3), odd, >= 1
  double gauss_sigma1_cells = 5.0;     ///< σ_1 of h_gau1, cells, > 0
  double gauss_sigma2_cells = 5.0;     ///< σ_2 of h_gau2, cells, > 0
  double mask_threshold_m = 0.03;      ///< d_th_ref of Eq. 4, m, >= 0
  int dilation_kx = 13;                ///< k_dx of Eqs. 5-6, cells, odd, >= 1
  int dilation_ky = 9;                 ///< k_dy of Eqs. 5-6, cells, odd, >= 1
  int reference_kx = 25;               ///< k_refx of Eq. 8, cells, odd, >= 1
  int reference_ky = 25;               ///< k_refy of Eq. 8, cells, odd, >= 1
  double reference_sigma_cells = 5.0;  ///< σ_ref of Eq. 8, cells, > 0
  double traverse_threshold_m = 0.05;  ///< d_th_trav of Eq. 10, m, >= 0
  /// Deviation (the paper assumes every cell is observed): h_d_gau (Eq. 3) only where every
  /// map cell of h_gau1's (2·k_2+1)² window holds data, else no data (so no edge, Eq. 4).
  /// false: the difference of the two normalised windows wherever both have data.
  bool edges_need_observed_window = true;
};

/// Reads a `grid_map:` block (every key optional; defaults are Table 1).
GridMapParams read_grid_map_params(const core::ConfigNode& node);

/// Eq. 6, rounded up to the next odd number of cells (a window needs a centre). With Table 1's
/// kinematics this gives Table 1's k_dx = 13 (12.9 → 13) and k_dy = 9 (7.9 → 9).
int dilation_kernel_cells(double extent_m, double resolution_m);

/// The map's geometry.
GridGeometry make_geometry(const GridMapParams& params);

/// Computes every layer after h_elev (§4.2.2, Eqs. 2–10), in place. h_elev must be set.
void compute_reference_layers(GridMap& map, const GridMapParams& params);

/// §4.2 with buffers kept from call to call (no large allocation per tick; page faults of
/// fresh ~0.5 MB buffers cost more than the whole computation). One per controller; not
/// thread-safe. The result equals build_map()'s.
class MapBuilder {
 public:
  explicit MapBuilder(GridMapParams params) : params_(std::move(params)) {}
  /// R → B, crop to d_max, drop points whose cylinder cannot reach the map (exact: they change
  /// nothing), voxelise, dilate, then every layer.
  GridMap build(const core::PointCloud& cloud, double roll_rad, double pitch_rad,
                const core::Vec3& p_RO_R, const DilationShape& shape);
  const GridMapParams& params() const { return params_; }

 private:
  GridMapParams params_;
  std::vector<core::Vec3> points_B_;
  std::vector<core::Vec3> voxels_B_;
  VoxelWorkspace workspace_;
  DilationWorkspace dilation_workspace_;
};

/// The whole of §4.2 for one cloud: R → B (roll, pitch of the IMU; origin p_RO_R), crop,
/// voxelise, dilate (Eq. 1), then every layer.
GridMap build_map(const core::PointCloud& cloud, double roll_rad, double pitch_rad,
                  const core::Vec3& p_RO_R, const DilationShape& shape,
                  const GridMapParams& params);

}  // namespace crawlbench::perception
