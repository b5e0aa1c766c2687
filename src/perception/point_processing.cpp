#include "perception/point_processing.hpp"

#include <algorithm>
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

VoxelGrid::VoxelGrid(double voxel_m, double extent_x_m, double extent_y_m)
    : voxel_m_(voxel_m),
      inv_voxel_m_(1.0 / voxel_m),
      half_x_(static_cast<int>(std::ceil(extent_x_m / voxel_m))),
      half_y_(static_cast<int>(std::ceil(extent_y_m / voxel_m))),
      side_x_(2 * half_x_ + 1),
      side_y_(2 * half_y_ + 1) {}

void voxelize(const std::vector<core::Vec3>& points_B, double voxel_m, double extent_m,
              VoxelWorkspace& ws, std::vector<core::Vec3>& out) {
  out.clear();
  if (!(voxel_m > 0.0)) {
    out = points_B;
    return;
  }
  const VoxelGrid grid(voxel_m, extent_m, extent_m);
  ws.column_of.resize(points_B.size());
  ws.level_of.resize(points_B.size());
  for (size_t k = 0; k < points_B.size(); ++k) {
    if (!grid.locate(points_B[k], ws.column_of[k], ws.level_of[k])) {
      ws.column_of[k] = VoxelWorkspace::kOutside;
    }
  }
  voxelize_located(points_B, grid, ws, out);
}

void voxelize_located(const std::vector<core::Vec3>& points_B, const VoxelGrid& grid,
                      VoxelWorkspace& ws, std::vector<core::Vec3>& out) {
  out.clear();
  const size_t n_columns = grid.column_count();
  // Counting sort by (x, y) column.
  ws.start.assign(n_columns + 1, 0);
  for (size_t k = 0; k < points_B.size(); ++k) {
    if (ws.column_of[k] != VoxelWorkspace::kOutside) ++ws.start[ws.column_of[k] + 1];
  }
  for (size_t c = 0; c < n_columns; ++c) ws.start[c + 1] += ws.start[c];
  ws.sorted.resize(ws.start[n_columns]);
  ws.fill.assign(ws.start.begin(), ws.start.end() - 1);
  for (size_t k = 0; k < points_B.size(); ++k) {
    if (ws.column_of[k] == VoxelWorkspace::kOutside) continue;
    ws.sorted[ws.fill[ws.column_of[k]]++] = {ws.level_of[k], static_cast<uint32_t>(k)};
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
      // x / 1 is x to the bit, so a voxel of one point skips the three divisions.
      out.push_back(run_end - run == 1 ? sum
                                       : core::Vec3(sum / static_cast<double>(run_end - run)));
      run = run_end;
    }
  }
}

LayerData dilated_elevation(const GridGeometry& geometry, const std::vector<core::Vec3>& points_B,
                            const DilationShape& shape) {
  DilationWorkspace workspace;
  return dilated_elevation(geometry, points_B, shape, workspace);
}

LayerData dilated_elevation(const GridGeometry& geometry, const std::vector<core::Vec3>& points_B,
                            const DilationShape& shape, DilationWorkspace& ws) {
  constexpr double kUnreached = -std::numeric_limits<double>::infinity();
  const double a = geometry.resolution();
  const double inv_a = 1.0 / a;
  const double half_cell = 0.5 * a;
  const double r = shape.radius_m;
  const double r2 = r * r;
  const double half_w = 0.5 * shape.width_m;
  const int n_x = geometry.size_x();
  const int n_y = geometry.size_y();
  const int c_x = (n_x - 1) / 2, c_y = (n_y - 1) / 2;
  ws.cell_x.resize(static_cast<size_t>(n_x));
  for (int i = 0; i < n_x; ++i) ws.cell_x[static_cast<size_t>(i)] = geometry.cell_x(i);
  // Eq. 1's height over a cell depends on dx alone, and in y a cylinder reaches a contiguous
  // run of rows. So each point writes its column heights once, into the row where its run
  // starts, in a layer per run length; a maximum over each run then gives every cell the
  // maximum over exactly the points that reach it, as writing every cell of every run would.
  // A maximum is exact, so the map is the same to the last bit (tests/perception:
  // DilatedElevation.SameToTheLastBitAsWritingEveryCell), at a third of the writes.
  ws.run_starts.resize(static_cast<size_t>(n_y) + 1);  // by run length
  ws.used.assign(static_cast<size_t>(n_y) + 1, 0);
  auto reaches_row = [&](const core::Vec3& m, int j) {
    // y: the cylinder spans [m_y − w_f/2, m_y + w_f/2]; it reaches the footprint when the
    // distance from m_y to it is at most w_f/2.
    return !(std::max(0.0, std::abs(geometry.cell_y(j) - m.y()) - half_cell) > half_w);
  };
  // The candidate cells' bounds only need to hold every cell the exact tests below accept, so
  // they multiply by 1/α (within 1e-15 cells of dividing) and keep a slack of 1e-9 cells; an
  // offset of 2^20 cells makes the truncating cast a floor for any map.
  constexpr double kOffset = 1048576.0;
  const int offset = static_cast<int>(kOffset);
  auto floor_cells = [&](double t) { return static_cast<int>(t + kOffset) - offset; };
  auto ceil_cells = [&](double t) { return -floor_cells(-t); };
  // voxelize() leaves each voxel column's points in ascending z: walking backwards meets the
  // highest first, and a lower point can then often be skipped cell by cell without its square
  // root (below).
  for (auto it = points_B.rbegin(); it != points_B.rend(); ++it) {
    const core::Vec3& m = *it;
    if (!(std::abs(m.x()) < 0.5 * kOffset * a && std::abs(m.y()) < 0.5 * kOffset * a)) {
      continue;  // no cell of a map of fewer than 2^20 cells lies this far (or NaN)
    }
    // The cells whose footprint comes within r_p (x) and w_f/2 (y) of the point, with a slack
    // of 1e-9 cells; the exact test of each row and column follows.
    const int i_lo = std::max(0, ceil_cells((m.x() - r - half_cell) * inv_a - 1e-9) + c_x);
    const int i_hi = std::min(n_x - 1, floor_cells((m.x() + r + half_cell) * inv_a + 1e-9) + c_x);
    int j_lo = std::max(0, ceil_cells((m.y() - half_w - half_cell) * inv_a - 1e-9) + c_y);
    int j_hi = std::min(n_y - 1, floor_cells((m.y() + half_w + half_cell) * inv_a + 1e-9) + c_y);
    // The distance to a row's footprint grows away from m_y, so the rows reached are a run.
    while (j_lo <= j_hi && !reaches_row(m, j_lo)) ++j_lo;
    while (j_hi >= j_lo && !reaches_row(m, j_hi)) --j_hi;
    if (i_lo > i_hi || j_lo > j_hi) continue;
    const size_t length = static_cast<size_t>(j_hi - j_lo + 1);
    LayerData& starts = ws.run_starts[length];
    if (!ws.used[length]) {
      ws.used[length] = 1;
      if (starts.rows() != n_x || starts.cols() != n_y) starts.resize(n_x, n_y);
      starts.setConstant(kUnreached);
    }
    double* start_column = &starts(0, j_lo);  // column-major: i runs contiguously
    // No cell gets more than m_z + r_p (sqrt is monotone and sqrt(r_p²) is r_p in IEEE
    // arithmetic, and so is the rounded sum), so a cell already that high keeps its value.
    const double top = m.z() + r;
    const double* cell_x = ws.cell_x.data();
    for (int i = i_lo; i <= i_hi; ++i) {
      if (!(top > start_column[i])) continue;
      const double dx = std::max(0.0, std::abs(cell_x[i] - m.x()) - half_cell);
      // Upper half of the circle r_p(cos θ, sin θ) in the x–z plane (Eq. 1); not reached
      // beyond it. Over the point's own cell dx is 0 and the height is the top itself.
      if (dx > r) continue;
      const double z = dx == 0.0 ? top : m.z() + std::sqrt(r2 - dx * dx);
      if (z > start_column[i]) start_column[i] = z;
    }
  }

  LayerData h = LayerData::Constant(n_x, n_y, kUnreached);
  for (size_t length = 1; length < ws.run_starts.size(); ++length) {
    if (!ws.used[length]) continue;
    const LayerData& starts = ws.run_starts[length];
    for (int j0 = 0; j0 < n_y; ++j0) {
      const double* from = &starts(0, j0);
      const int j_end = std::min(n_y, j0 + static_cast<int>(length));
      for (int j = j0; j < j_end; ++j) {
        double* to = &h(0, j);
        for (int i = 0; i < n_x; ++i) {
          if (from[i] > to[i]) to[i] = from[i];
        }
      }
    }
  }
  // No cylinder reached the cell: no data.
  h = (h == kUnreached).select(kNoData, h);
  return h;
}

}  // namespace crawlbench::perception
