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
  constexpr double kUnreached = -std::numeric_limits<double>::infinity();
  const double a = geometry.resolution();
  const double half_cell = 0.5 * a;
  const double r = shape.radius_m;
  const double r2 = r * r;
  const double half_w = 0.5 * shape.width_m;
  const int n_x = geometry.size_x();
  const int n_y = geometry.size_y();
  const int c_x = (n_x - 1) / 2, c_y = (n_y - 1) / 2;
  // Eq. 1's height over a cell depends on dx alone, and in y a cylinder reaches a contiguous
  // run of rows. So each point writes its column heights once, into the row where its run
  // starts, in a layer per run length; a maximum over each run then gives every cell the
  // maximum over exactly the points that reach it, as writing every cell of every run would.
  // A maximum is exact, so the map is the same to the last bit (tests/perception:
  // DilatedElevation.SameToTheLastBitAsWritingEveryCell), at a third of the writes.
  std::vector<LayerData> run_starts(static_cast<size_t>(n_y) + 1);  // by run length
  auto reaches_row = [&](const core::Vec3& m, int j) {
    // y: the cylinder spans [m_y − w_f/2, m_y + w_f/2]; it reaches the footprint when the
    // distance from m_y to it is at most w_f/2.
    return !(std::max(0.0, std::abs(geometry.cell_y(j) - m.y()) - half_cell) > half_w);
  };
  // voxelize() leaves each voxel column's points in ascending z: walking backwards meets the
  // highest first, and a lower point can then often be skipped cell by cell without its square
  // root (below).
  for (auto it = points_B.rbegin(); it != points_B.rend(); ++it) {
    const core::Vec3& m = *it;
    // The cells whose footprint comes within r_p (x) and w_f/2 (y) of the point, with a slack
    // of 1e-9 cells; the exact test of each row and column follows.
    const int i_lo =
        std::max(0, static_cast<int>(std::ceil((m.x() - r - half_cell) / a - 1e-9)) + c_x);
    const int i_hi =
        std::min(n_x - 1, static_cast<int>(std::floor((m.x() + r + half_cell) / a + 1e-9)) + c_x);
    int j_lo =
        std::max(0, static_cast<int>(std::ceil((m.y() - half_w - half_cell) / a - 1e-9)) + c_y);
    int j_hi = std::min(
        n_y - 1, static_cast<int>(std::floor((m.y() + half_w + half_cell) / a + 1e-9)) + c_y);
    // The distance to a row's footprint grows away from m_y, so the rows reached are a run.
    while (j_lo <= j_hi && !reaches_row(m, j_lo)) ++j_lo;
    while (j_hi >= j_lo && !reaches_row(m, j_hi)) --j_hi;
    if (i_lo > i_hi || j_lo > j_hi) continue;
    const int n_i = i_hi - i_lo + 1;
    LayerData& starts = run_starts[static_cast<size_t>(j_hi - j_lo + 1)];
    if (starts.size() == 0) starts = LayerData::Constant(n_x, n_y, kUnreached);
    double* start_column = &starts(i_lo, j_lo);  // column-major: i runs contiguously
    // No cell gets more than m_z + r_p (sqrt is monotone and sqrt(r_p²) is r_p in IEEE
    // arithmetic, and so is the rounded sum), so a cell already that high keeps its value.
    const double top = m.z() + r;
    for (int di = 0; di < n_i; ++di) {
      if (!(top > start_column[di])) continue;
      const double dx = std::max(0.0, std::abs(geometry.cell_x(i_lo + di) - m.x()) - half_cell);
      // Upper half of the circle r_p(cos θ, sin θ) in the x–z plane (Eq. 1); not reached
      // beyond it.
      if (dx > r) continue;
      const double z = m.z() + std::sqrt(r2 - dx * dx);
      if (z > start_column[di]) start_column[di] = z;
    }
  }
  LayerData h = LayerData::Constant(n_x, n_y, kUnreached);
  for (size_t length = 1; length < run_starts.size(); ++length) {
    const LayerData& starts = run_starts[length];
    if (starts.size() == 0) continue;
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
