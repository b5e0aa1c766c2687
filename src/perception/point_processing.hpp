#pragma once
/// Point cloud processing of Kanazawa et al. 2025 §4.2.1: R → B with the IMU's roll and pitch,
/// crop to d_max, voxelise, and the elevation map of the cloud dilated by Eq. 1.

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

/// Buffers voxelize() reuses from call to call (a control loop should not allocate per tick).
struct VoxelWorkspace {
  std::vector<uint32_t> column_of;
  std::vector<uint32_t> start;
  std::vector<uint32_t> fill;
  std::vector<std::pair<int64_t, uint32_t>> sorted;  ///< (z voxel, point index)
};
/// As voxelize(), writing into `out` (cleared first; must not alias the input).
void voxelize(const std::vector<core::Vec3>& points_B, double voxel_m, double extent_m,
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

}  // namespace crawlbench::perception
