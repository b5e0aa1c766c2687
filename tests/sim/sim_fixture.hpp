#pragma once
// Shared setup of the sim tests: the crawler from assets/, a default physics config and helpers.

#include <filesystem>

#include "core/frames.hpp"
#include "robot/robot_model.hpp"
#include "sim/world.hpp"
#include "test_terrains.hpp"

namespace crawlbench::sim::testing {

inline const robot::RobotModel& crawler() {
  static const robot::RobotModel model = robot::load_robot(
      std::filesystem::path(CRAWLBENCH_SOURCE_DIR) / "assets" / "crawler" / "robot.yaml");
  return model;
}

/// Robot origin height at rest on ground z = 0: pulley radius plus the hull margin and a hair.
inline constexpr double kRestHeight = 0.082 + 0.003;

inline core::Pose start_pose(double x = 0.0, double y = 0.0, double yaw = 0.0, double z = 0.0) {
  return core::make_pose(core::Vec3(x, y, z + kRestHeight), 0.0, 0.0, yaw);
}

inline double yaw_of(const core::Pose& X) { return core::rpy_from_rotation(X.linear()).yaw; }
inline double pitch_of(const core::Pose& X) { return core::rpy_from_rotation(X.linear()).pitch; }

}  // namespace crawlbench::sim::testing
