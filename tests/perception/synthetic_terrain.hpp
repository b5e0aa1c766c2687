#pragma once
// Synthetic terrain clouds for the perception and control tests: dense points sampled on a
// height field in W, seen from a robot pose X_WR (points returned in R).

#include <cmath>
#include <functional>
#include <vector>

#include "core/frames.hpp"
#include "core/point_cloud.hpp"

namespace crawlbench::test {

/// Heights z = height(x, y) sampled on a grid of spacing `spacing` over |x|, |y| <= half (in
/// W, around the robot), plus points on vertical faces where neighbouring samples differ,
/// so a step has its riser. The grid is offset by `offset` to keep samples off cell and voxel
/// boundaries. Returns points in R for the robot pose X_WR.
inline core::PointCloud height_field_cloud(const std::function<double(double, double)>& height,
                                           const core::Pose& X_WR, double half = 1.2,
                                           double spacing = 0.013, double offset = 0.0037) {
  core::PointCloud cloud;
  const core::Pose X_RW = X_WR.inverse();
  const core::Vec3 c = X_WR.translation();
  const int n = static_cast<int>(std::ceil(2 * half / spacing));
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const double x = c.x() - half + offset + a * spacing;
      const double y = c.y() - half + offset + b * spacing;
      const double z = height(x, y);
      cloud.points_R.push_back(X_RW * core::Vec3(x, y, z));
      // The riser between this sample and the next one in x.
      const double z_next = height(x + spacing, y);
      const double lo = std::min(z, z_next);
      const double hi = std::max(z, z_next);
      for (double zz = lo + spacing; zz < hi; zz += spacing) {
        cloud.points_R.push_back(X_RW * core::Vec3(x + 0.5 * spacing, y, zz));
      }
    }
  }
  return cloud;
}

}  // namespace crawlbench::test
