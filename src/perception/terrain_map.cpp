#include "perception/terrain_map.hpp"

#include <cmath>
#include <string>

#include "perception/filters.hpp"

namespace crawlbench::perception {

namespace {

using core::ConfigNode;
using core::Range;

void check_odd(const ConfigNode& node, std::string_view key, int value) {
  if (node.has(key) && value % 2 == 0) {
    node.error_at(key, "expected an odd number of cells (a kernel has a centre), found " +
                           std::to_string(value));
  }
}

}  // namespace

GridMapParams read_grid_map_params(const ConfigNode& node) {
  GridMapParams g;
  node.read("half_length_x_m", g.half_length_x_m, Range::positive());
  node.read("half_width_y_m", g.half_width_y_m, Range::positive());
  node.read("resolution_m", g.resolution_m, Range::left_open(0.0, 1.0));
  node.read("crop_radius_m", g.crop_radius_m, Range::positive());
  node.read("voxel_size_m", g.voxel_size_m, Range::closed(0.0, 1.0));
  node.read("median_kernel", g.median_kernel, Range::at_least(1));
  node.read("gauss_k2", g.gauss_k2, Range::at_least(1));
  node.read("gauss_sigma1_cells", g.gauss_sigma1_cells, Range::positive());
  node.read("gauss_sigma2_cells", g.gauss_sigma2_cells, Range::positive());
  node.read("mask_threshold_m", g.mask_threshold_m, Range::non_negative());
  node.read("dilation_kx", g.dilation_kx, Range::at_least(1));
  node.read("dilation_ky", g.dilation_ky, Range::at_least(1));
  node.read("reference_kx", g.reference_kx, Range::at_least(1));
  node.read("reference_ky", g.reference_ky, Range::at_least(1));
  node.read("reference_sigma_cells", g.reference_sigma_cells, Range::positive());
  node.read("traverse_threshold_m", g.traverse_threshold_m, Range::non_negative());
  node.read("edges_need_observed_window", g.edges_need_observed_window);
  check_odd(node, "median_kernel", g.median_kernel);
  check_odd(node, "gauss_k2", g.gauss_k2);
  check_odd(node, "dilation_kx", g.dilation_kx);
  check_odd(node, "dilation_ky", g.dilation_ky);
  check_odd(node, "reference_kx", g.reference_kx);
  check_odd(node, "reference_ky", g.reference_ky);
  if (g.half_length_x_m / g.resolution_m > 500 || g.half_width_y_m / g.resolution_m > 500) {
    node.error("grid_map: more than 1001 cells along an axis (half-extent / resolution > 500)");
  }
  return g;
}

int dilation_kernel_cells(double extent_m, double resolution_m) {
  // The 1e-9 keeps an exact multiple (e.g. 13.0000000001 from round-off) from growing by 2.
  int k = static_cast<int>(std::ceil(extent_m / resolution_m - 1e-9));
  if (k < 1) k = 1;
  if (k % 2 == 0) ++k;
  return k;
}

GridGeometry make_geometry(const GridMapParams& params) {
  return GridGeometry(params.half_length_x_m, params.half_width_y_m, params.resolution_m);
}

void compute_reference_layers(GridMap& map, const GridMapParams& p) {
  const LayerData& elev = map.layer(Layer::kElevation);
  map.layer(Layer::kMedian) = median_filter(elev, p.median_kernel);
  // Eqs. 2-3. The text says the smoothing is applied to h_elev (not h_med); we follow it.
  map.layer(Layer::kGauss1) =
      gaussian_filter(elev, 2 * p.gauss_k2 + 1, 2 * p.gauss_k2 + 1, p.gauss_sigma1_cells);
  map.layer(Layer::kGauss2) = gaussian_filter(elev, p.gauss_k2, p.gauss_k2, p.gauss_sigma2_cells);
  map.layer(Layer::kGaussDiff) = difference(map.layer(Layer::kGauss2), map.layer(Layer::kGauss1));
  if (p.edges_need_observed_window) {
    // Near unobserved cells the two normalised windows average different stretches of the
    // terrain (the larger one more of what lies behind), so on a slope their difference reads
    // as an edge where only the data ends: on the stairs the sensor, below the landing, sees
    // 0.1-0.2 m of it, and the edge mask spread the landing's height over the robot's centre.
    const int k1 = 2 * p.gauss_k2 + 1;
    LayerData& diff = map.layer(Layer::kGaussDiff);
    diff = (fully_observed(elev, k1, k1) > 0.5).select(diff, kNoData);
  }
  // Eq. 4.
  map.layer(Layer::kEdgeMask) = threshold_mask(map.layer(Layer::kGaussDiff), p.mask_threshold_m);
  // Eq. 5, with −∞ outside the mask.
  map.layer(Layer::kMaskedDilation) = masked_dilation(
      map.layer(Layer::kEdgeMask), map.layer(Layer::kMedian), p.dilation_kx, p.dilation_ky);
  // Eq. 7.
  map.layer(Layer::kDilated) = max_of(map.layer(Layer::kMaskedDilation), map.layer(Layer::kMedian));
  // Eq. 8.
  map.layer(Layer::kReference) = gaussian_filter(map.layer(Layer::kDilated), p.reference_kx,
                                                 p.reference_ky, p.reference_sigma_cells);
  // Eq. 9.
  map.layer(Layer::kReferenceDiff) =
      absolute_difference(map.layer(Layer::kReference), map.layer(Layer::kMedian));
  // Eq. 10.
  map.layer(Layer::kTraversalMask) =
      threshold_mask(map.layer(Layer::kReferenceDiff), p.traverse_threshold_m);
}

GridMap MapBuilder::build(const core::PointCloud& cloud, double roll_rad, double pitch_rad,
                          const core::Vec3& p_RO_R, const DilationShape& shape) {
  GridMap map(make_geometry(params_));
  const GridGeometry& g = map.geometry();
  // R_BR = Ry(pitch)·Rx(roll), as to_base_frame(); crop as crop_radius().
  const core::Mat3 R_BR = core::rot_y(pitch_rad) * core::rot_x(roll_rad);
  const double d2 = params_.crop_radius_m * params_.crop_radius_m;
  // The farthest a point can lie from the map and still raise a cell (Eq. 1's cylinder).
  const double reach_x = ((g.size_x() - 1) / 2 + 0.5) * g.resolution() + shape.radius_m + 1e-9;
  const double reach_y = ((g.size_y() - 1) / 2 + 0.5) * g.resolution() + 0.5 * shape.width_m + 1e-9;
  // Every kept point lies within the reach and the crop, so the voxel columns need only span
  // them (the columns' order, x then y, does not depend on their extent).
  const bool voxelized = params_.voxel_size_m > 0.0;
  const VoxelGrid grid(voxelized ? params_.voxel_size_m : 1.0,
                       std::min(params_.crop_radius_m, reach_x),
                       std::min(params_.crop_radius_m, reach_y));
  // One pass takes each point to B, crops it and finds its voxel (voxelize() in two parts).
  // B's y rejects most points, so it comes first. Each coordinate is the sum Eigen's
  // R_BR * (p_R − p_RO_R) forms (x and y from the left, z from the right: its packets hold
  // two rows), so every point is the same double as before this was written out.
  const double r00 = R_BR(0, 0), r01 = R_BR(0, 1), r02 = R_BR(0, 2);
  const double r10 = R_BR(1, 0), r11 = R_BR(1, 1), r12 = R_BR(1, 2);
  const double r20 = R_BR(2, 0), r21 = R_BR(2, 1), r22 = R_BR(2, 2);
  const size_t n = cloud.points_R.size();
  points_B_.resize(n);
  workspace_.column_of.resize(n);
  workspace_.level_of.resize(n);
  size_t kept = 0;
  for (const core::Vec3& p_R : cloud.points_R) {
    const double vx = p_R.x() - p_RO_R.x(), vy = p_R.y() - p_RO_R.y(), vz = p_R.z() - p_RO_R.z();
    const double y = r10 * vx + r11 * vy + r12 * vz;
    if (!(std::abs(y) <= reach_y)) continue;  // also NaN
    const double x = r00 * vx + r01 * vy + r02 * vz;
    if (!(std::abs(x) <= reach_x) || x * x + y * y > d2) continue;
    const core::Vec3 p(x, y, r20 * vx + (r21 * vy + r22 * vz));
    if (!std::isfinite(p.z())) continue;
    if (voxelized && !grid.locate(p, workspace_.column_of[kept], workspace_.level_of[kept])) {
      continue;  // no voxel holds it: voxelize() would drop it
    }
    points_B_[kept++] = p;
  }
  points_B_.resize(kept);
  if (voxelized) {
    voxelize_located(points_B_, grid, workspace_, voxels_B_);
  } else {
    voxels_B_ = points_B_;
  }
  map.layer(Layer::kElevation) = dilated_elevation(g, voxels_B_, shape, dilation_workspace_);
  compute_reference_layers(map, params_);
  return map;
}

GridMap build_map(const core::PointCloud& cloud, double roll_rad, double pitch_rad,
                  const core::Vec3& p_RO_R, const DilationShape& shape,
                  const GridMapParams& params) {
  MapBuilder builder(params);
  return builder.build(cloud, roll_rad, pitch_rad, p_RO_R, shape);
}

}  // namespace crawlbench::perception
