#pragma once
/// A point cloud as a driver delivers it: points in the robot frame R with a time per point.
/// Every map source (oracle, lidar, lidar_accumulated) produces one, so the perception code
/// cannot tell which it gets.

#include <vector>

#include "core/frames.hpp"

namespace crawlbench::core {

struct PointCloud {
  std::vector<Vec3> points_R;  ///< (n_points), metres, robot frame R
  std::vector<double> time_s;  ///< (n_points) or empty, seconds since the start of the scan
  double stamp_s = 0.0;        ///< simulation time at which the cloud is complete
};

}  // namespace crawlbench::core
