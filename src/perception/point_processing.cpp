#include "perception/point_processing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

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
  const int half = static_cast<int>(std::ceil(extent_m / voxel_m));
  const int side = 2 * half + 1;
  const size_t n_columns = static_cast<size_t>(side) * side;
  struct Keyed {
    int64_t z_key;
    uint32_t index;
  };
  // Counting sort by (x, y) column.
  std::vector<uint32_t> column_of(points_B.size(), UINT32_MAX);
  std::vector<uint32_t> start(n_columns + 1, 0);
  for (size_t k = 0; k < points_B.size(); ++k) {
    const core::Vec3& p = points_B[k];
    const int ix = static_cast<int>(std::floor(p.x() / voxel_m + 0.5)) + half;
    const int iy = static_cast<int>(std::floor(p.y() / voxel_m + 0.5)) + half;
    if (ix < 0 || ix >= side || iy < 0 || iy >= side || !std::isfinite(p.z())) continue;
    column_of[k] = static_cast<uint32_t>(ix * side + iy);
    ++start[column_of[k] + 1];
  }
  for (size_t c = 0; c < n_columns; ++c) start[c + 1] += start[c];
  std::vector<Keyed> sorted(start[n_columns]);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < points_B.size(); ++k) {
    if (column_of[k] == UINT32_MAX) continue;
    const int64_t iz = static_cast<int64_t>(std::floor(points_B[k].z() / voxel_m + 0.5));
    sorted[fill[column_of[k]]++] = {iz, static_cast<uint32_t>(k)};
  }
  std::vector<core::Vec3> out;
  out.reserve(sorted.size() / 2 + 1);
  for (size_t c = 0; c < n_columns; ++c) {
    const auto begin = sorted.begin() + start[c];
    const auto end = sorted.begin() + start[c + 1];
    if (begin == end) continue;
    // Stable so that the centroid sums in input order: deterministic to the last bit.
    std::stable_sort(begin, end, [](const Keyed& a, const Keyed& b) { return a.z_key < b.z_key; });
    for (auto run = begin; run != end;) {
      auto run_end = run;
      core::Vec3 sum = core::Vec3::Zero();
      while (run_end != end && run_end->z_key == run->z_key) {
        sum += points_B[run_end->index];
        ++run_end;
      }
      out.push_back(sum / static_cast<double>(run_end - run));
      run = run_end;
    }
  }
  return out;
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
  for (const core::Vec3& m : points_B) {
    // Cells whose footprint comes within r_p (x) and w_f/2 (y) of the point. The index range
    // is generous by one cell; the exact test below decides.
    const int i_lo = std::max(0, geometry.index_x(m.x() - r - half_cell) - 1);
    const int i_hi = std::min(n_x - 1, geometry.index_x(m.x() + r + half_cell) + 1);
    const int j_lo = std::max(0, geometry.index_y(m.y() - half_w - half_cell) - 1);
    const int j_hi = std::min(n_y - 1, geometry.index_y(m.y() + half_w + half_cell) + 1);
    if (i_lo > i_hi || j_lo > j_hi) continue;
    for (int j = j_lo; j <= j_hi; ++j) {
      // y: the cylinder spans [m_y − w_f/2, m_y + w_f/2]; it reaches the footprint when the
      // distance from m_y to it is at most w_f/2. Height does not depend on y (Eq. 1: h).
      const double dy = std::max(0.0, std::abs(geometry.cell_y(j) - m.y()) - half_cell);
      if (dy > half_w) continue;
      for (int i = i_lo; i <= i_hi; ++i) {
        const double dx = std::max(0.0, std::abs(geometry.cell_x(i) - m.x()) - half_cell);
        if (dx > r) continue;
        // Upper half of the circle r_p(cos θ, sin θ) in the x–z plane (Eq. 1).
        const double z = m.z() + std::sqrt(r2 - dx * dx);
        if (z > h(i, j)) h(i, j) = z;
      }
    }
  }
  // No cylinder reached the cell: no data.
  h = (h == -std::numeric_limits<double>::infinity()).select(kNoData, h);
  return h;
}

}  // namespace crawlbench::perception
