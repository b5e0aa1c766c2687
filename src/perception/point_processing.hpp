#pragma once
/// Point cloud processing of Kanazawa et al. 2025 §4.2.1: R → B with the IMU's roll and pitch,
/// crop to d_max, voxelise, and the elevation map of the cloud dilated by Eq. 1.

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/frames.hpp"
#include "perception/grid_map.hpp"

namespace crawlbench::perception {

/// Points p_R of R expressed in B: p_B = Ry(pitch)·Rx(roll)·(p_R − p_RO_R). B's origin O is
/// the map origin given in R (the centre of the four flipper joints, so heights in B are
/// relative to the pulley axes, as the paper's model needs: DESIGN.md, Eq. 16). Yaw is 0 in B.
std::vector<core::Vec3> to_base_frame(const std::vector<core::Vec3>& points_R, double roll_rad,
                                      double pitch_rad, const core::Vec3& p_RO_R);

/// Keeps the points within radius d_max of B's origin in the XY plane (§4.2.1). Points with a
/// non-finite coordinate are dropped too.
std::vector<core::Vec3> crop_radius(const std::vector<core::Vec3>& points_B, double d_max_m);

/// Voxel grid filter: one point per occupied cubic voxel of edge `voxel_m`, the centroid of the
/// points in it (the paper only says "voxelization to homogenize the density"). Voxels are
/// aligned with B's origin. Points must lie within ±extent_m of the origin in x and y (use
/// crop_radius first); others are dropped. voxel_m <= 0 returns the input unchanged.
/// O(n + (2·extent/voxel)²): a counting sort by column, then a small sort per column.
/// Output order: by column (x, then y), then z — deterministic for a given input.
std::vector<core::Vec3> voxelize(const std::vector<core::Vec3>& points_B, double voxel_m,
                                 double extent_m);

/// The voxels of voxelize(): edge voxel_m > 0, aligned with B's origin, columns over
/// ±extent_x_m in x and ±extent_y_m in y, ordered by x, then y.
class VoxelGrid {
 public:
  VoxelGrid(double voxel_m, double extent_x_m, double extent_y_m);
  /// The column and z level of p (each coordinate's floor(c / voxel + 0.5)); false when p lies
  /// outside the extent or has a z no voxel index can hold (NaN, inf, beyond 1e15 voxels).
  bool locate(const core::Vec3& p, uint32_t& column, int64_t& level) const {
    // Most points take the three products at once, with one test of all their fractions
    // (no branch per coordinate); a point for which any of them could differ from the
    // division takes index() per coordinate.
    double kx, ky, kz;
    if (!(near_index(p.x(), kx) & near_index(p.y(), ky) & near_index(p.z(), kz))) {
      // A z no voxel index can hold (tested on the product unless it is near the bound).
      const double az = std::abs(p.z());
      if (!(az * inv_voxel_m_ < 1e14) && !(az / voxel_m_ < 1e15)) return false;
      kx = index(p.x());
      ky = index(p.y());
      kz = index(p.z());
    }
    // In doubles first: a point far away (or not finite) must not reach an int cast.
    const double fx = kx + half_x_;
    const double fy = ky + half_y_;
    if (!(fx >= 0 && fx < side_x_ && fy >= 0 && fy < side_y_)) return false;
    column = static_cast<uint32_t>(static_cast<int>(fx) * side_y_ + static_cast<int>(fy));
    level = static_cast<int64_t>(kz);
    return true;
  }
  size_t column_count() const { return static_cast<size_t>(side_x_) * side_y_; }

 private:
  /// floor(c / voxel + 0.5) by the product with 1/voxel, into k; false where that could
  /// differ from the division (the product lies within a few ulps of the quotient): a value
  /// within 1e-6 of a voxel boundary, beyond 1e6 voxels or not finite. Without branches.
  bool near_index(double c, double& k) const {
    // Adding and taking away 1.5 · 2^52 rounds a double below 2^51 to the nearest integer.
    // The one nearest t − 1/2 is t's floor unless t lies within 1e-6 of an integer, which the
    // test of the fraction excludes (t − k in (0, 1) holds for the floor alone).
    constexpr double kRound = 6755399441055744.0;
    const double t = c * inv_voxel_m_ + 0.5;
    k = ((t - 0.5) + kRound) - kRound;
    const double fraction = t - k;
    return (std::abs(t) < 1e6) & (fraction > 1e-6) & (fraction < 1.0 - 1e-6);
  }
  /// floor(c / voxel + 0.5), the same double as written (the product where near_index() says
  /// it decides).
  double index(double c) const {
    double k;
    return near_index(c, k) ? k : std::floor(c / voxel_m_ + 0.5);
  }

  double voxel_m_;
  double inv_voxel_m_;
  int half_x_;
  int half_y_;
  int side_x_;
  int side_y_;
};

/// Buffers voxelize() reuses from call to call (a control loop should not allocate per tick).
struct VoxelWorkspace {
  static constexpr uint32_t kOutside = UINT32_MAX;  ///< column_of of a point no voxel holds
  std::vector<uint32_t> column_of;  ///< per input point, VoxelGrid::locate()'s column
  std::vector<int64_t> level_of;    ///< per input point, its z level (where column_of holds one)
  std::vector<uint32_t> start;
  std::vector<uint32_t> fill;
  std::vector<std::pair<int64_t, uint32_t>> sorted;  ///< (z voxel, point index)
};
/// As voxelize(), writing into `out` (cleared first; must not alias the input).
void voxelize(const std::vector<core::Vec3>& points_B, double voxel_m, double extent_m,
              VoxelWorkspace& workspace, std::vector<core::Vec3>& out);
/// The second half of voxelize(), for a caller that has already located every point of
/// points_B in `grid` (workspace.column_of and level_of, one per point, kOutside to drop).
void voxelize_located(const std::vector<core::Vec3>& points_B, const VoxelGrid& grid,
                      VoxelWorkspace& workspace, std::vector<core::Vec3>& out);

/// The swept shape of Eq. 1: a horizontal cylinder of radius r_p with its axis along B's y,
/// w_f wide, around every point.
struct DilationShape {
  double radius_m = 0.082;  ///< r_p, > 0
  double width_m = 0.091;   ///< w_f, >= 0
};

/// h_elev (§4.2.1): the 2.5D elevation map of the expanded set M_ex of Eq. 1, computed exactly.
/// M_ex holds, for every point m, the cylinder surface m + [r_p cos θ, h, r_p sin θ]; its upper
/// envelope above (m_x + dx, m_y + dy) is m_z + sqrt(r_p² − dx²) for |dx| ≤ r_p, |dy| ≤ w_f/2.
/// A cell takes the highest point of M_ex whose (x, y) lies in its footprint [x_c ± α/2] ×
/// [y_c ± α/2] (closed), i.e. dx is the distance from m_x to the footprint (0 inside it). So a
/// cell is raised by the whole cylinder whenever the cylinder reaches into it — conservative by
/// at most α/2 horizontally, never lower than the exact envelope at any point of the cell.
/// Cells that no cylinder reaches hold NaN (no data).
LayerData dilated_elevation(const GridGeometry& geometry, const std::vector<core::Vec3>& points_B,
                            const DilationShape& shape);

/// Buffers dilated_elevation() reuses from call to call.
struct DilationWorkspace {
  std::vector<LayerData> run_starts;  ///< by run length in rows
  std::vector<char> used;             ///< run_starts[length] holds this call's values
  std::vector<double> cell_x;         ///< GridGeometry::cell_x(i)
};
/// As dilated_elevation(), with buffers kept by the caller.
LayerData dilated_elevation(const GridGeometry& geometry, const std::vector<core::Vec3>& points_B,
                            const DilationShape& shape, DilationWorkspace& workspace);

}  // namespace crawlbench::perception
