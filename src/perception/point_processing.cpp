#include "perception/point_processing.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

namespace crawlbench::perception {

std::vector<core::Vec3> to_base_frame(const std::vector<core::Vec3>& points_R, double roll_rad,
                                      double pitch_rad, const core::Vec3& p_RO_R) {
  // R_BR = Ry(pitch)·Rx(roll): B shares R's yaw, so only the IMU's tilt is undone (§4.2.1).
  const core::Mat3 R_BR = core::rot_y(pitch_rad) * core::rot_x(roll_rad);
  std::vector<core::Vec3> points_B;
  points_B.reserve(points_R.size());
  for (const core::Vec3& p_R : points_R) points_B.push_back(R_BR * (p_R - p_RO_R));
  return points_B;
}

std::vector<core::Vec3> crop_radius(const std::vector<core::Vec3>& points_B, double d_max_m) {
  const double d2 = d_max_m * d_max_m;
  std::vector<core::Vec3> kept;
  kept.reserve(points_B.size());
  for (const core::Vec3& p : points_B) {
    if (!p.allFinite()) continue;
    if (p.x() * p.x() + p.y() * p.y() <= d2) kept.push_back(p);
  }
  return kept;
}

std::vector<core::Vec3> voxelize(const std::vector<core::Vec3>& points_B, double voxel_m,
                                 double extent_m) {
  if (!(voxel_m > 0.0)) return points_B;
  VoxelWorkspace workspace;
  std::vector<core::Vec3> out;
  voxelize(points_B, voxel_m, extent_m, workspace, out);
  return out;
}

void voxelize(const std::vector<core::Vec3>& points_B, double voxel_m, double extent_m,
              VoxelWorkspace& ws, std::vector<core::Vec3>& out) {
  out.clear();
  if (!(voxel_m > 0.0)) {
    out = points_B;
    return;
  }
  const int half = static_cast<int>(std::ceil(extent_m / voxel_m));
  const int side = 2 * half + 1;
  const size_t n_columns = static_cast<size_t>(side) * side;
  // Counting sort by (x, y) column.
  ws.column_of.assign(points_B.size(), UINT32_MAX);
  ws.start.assign(n_columns + 1, 0);
  for (size_t k = 0; k < points_B.size(); ++k) {
    const core::Vec3& p = points_B[k];
    // In doubles first: a point far away (or not finite) must not reach an int cast.
    const double fx = std::floor(p.x() / voxel_m + 0.5) + half;
    const double fy = std::floor(p.y() / voxel_m + 0.5) + half;
    if (!(fx >= 0 && fx < side && fy >= 0 && fy < side) || !(std::abs(p.z() / voxel_m) < 1e15)) {
      continue;  // outside the extent, or a z no voxel index can hold (NaN, inf)
    }
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    ws.column_of[k] = static_cast<uint32_t>(ix * side + iy);
    ++ws.start[ws.column_of[k] + 1];
  }
  for (size_t c = 0; c < n_columns; ++c) ws.start[c + 1] += ws.start[c];
  ws.sorted.resize(ws.start[n_columns]);
  ws.fill.assign(ws.start.begin(), ws.start.end() - 1);
  for (size_t k = 0; k < points_B.size(); ++k) {
    if (ws.column_of[k] == UINT32_MAX) continue;
    const int64_t iz = static_cast<int64_t>(std::floor(points_B[k].z() / voxel_m + 0.5));
    ws.sorted[ws.fill[ws.column_of[k]]++] = {iz, static_cast<uint32_t>(k)};
  }
  for (size_t c = 0; c < n_columns; ++c) {
    const auto begin = ws.sorted.begin() + ws.start[c];
    const auto end = ws.sorted.begin() + ws.start[c + 1];
    if (begin == end) continue;
    // Insertion sort by z voxel: columns hold a few points, and it is stable, so the centroid
    // sums run in input order (deterministic to the last bit).
    for (auto it = begin + 1; it < end; ++it) {
      const auto key = *it;
      auto hole = it;
      while (hole != begin && (hole - 1)->first > key.first) {
        *hole = *(hole - 1);
        --hole;
      }
      *hole = key;
    }
    for (auto run = begin; run != end;) {
      auto run_end = run;
      core::Vec3 sum = core::Vec3::Zero();
      while (run_end != end && run_end->first == run->first) {
        sum += points_B[run_end->second];
        ++run_end;
      }
      out.push_back(sum / static_cast<double>(run_end - run));
      run = run_end;
    }
  }
}

LayerData dilated_elevation(const GridGeometry& geometry, const std::vector<core::Vec3>& points_B,
                            const DilationShape& shape) {
  const double a = geometry.resolution();
  const double half_cell = 0.5 * a;
  const double r = shape.radius_m;
  const double r2 = r * r;
  const double half_w = 0.5 * shape.width_m;
  LayerData h = LayerData::Constant(geometry.size_x(), geometry.size_y(),
                                    -std::numeric_limits<double>::infinity());
  const int n_x = geometry.size_x();
  const int n_y = geometry.size_y();
  // The index span of one cylinder is at most 2·(r_p + α/2)/α + 1 cells (+1 for the slack).
  std::vector<double> column_z(static_cast<size_t>(2 * std::ceil((r + half_cell) / a) + 3));
  for (const core::Vec3& m : points_B) {
    // Exactly the cells whose footprint comes within r_p (x) and w_f/2 (y) of the point:
    // |x_c − m_x| ≤ r_p + α/2 and |y_c − m_y| ≤ w_f/2 + α/2.
    const int c_x = (n_x - 1) / 2, c_y = (n_y - 1) / 2;
    const int i_lo =
        std::max(0, static_cast<int>(std::ceil((m.x() - r - half_cell) / a - 1e-9)) + c_x);
    const int i_hi =
        std::min(n_x - 1, static_cast<int>(std::floor((m.x() + r + half_cell) / a + 1e-9)) + c_x);
    const int j_lo =
        std::max(0, static_cast<int>(std::ceil((m.y() - half_w - half_cell) / a - 1e-9)) + c_y);
    const int j_hi = std::min(
        n_y - 1, static_cast<int>(std::floor((m.y() + half_w + half_cell) / a + 1e-9)) + c_y);
    if (i_lo > i_hi || j_lo > j_hi) continue;
    // The height over column i depends on dx only (Eq. 1 has no y term): one sqrt per column.
    const int n_i = i_hi - i_lo + 1;
    assert(n_i <= static_cast<int>(column_z.size()));
    for (int di = 0; di < n_i; ++di) {
      const double dx = std::max(0.0, std::abs(geometry.cell_x(i_lo + di) - m.x()) - half_cell);
      // Upper half of the circle r_p(cos θ, sin θ) in the x–z plane (Eq. 1); −∞: not reached.
      column_z[di] =
          dx > r ? -std::numeric_limits<double>::infinity() : m.z() + std::sqrt(r2 - dx * dx);
    }
    for (int j = j_lo; j <= j_hi; ++j) {
      // y: the cylinder spans [m_y − w_f/2, m_y + w_f/2]; it reaches the footprint when the
      // distance from m_y to it is at most w_f/2.
      const double dy = std::max(0.0, std::abs(geometry.cell_y(j) - m.y()) - half_cell);
      if (dy > half_w) continue;
      for (int di = 0; di < n_i; ++di) {
        double& cell = h(i_lo + di, j);
        if (column_z[di] > cell) cell = column_z[di];
      }
    }
  }
  // No cylinder reached the cell: no data.
  h = (h == -std::numeric_limits<double>::infinity()).select(kNoData, h);
  return h;
}

}  // namespace crawlbench::perception
