#pragma once
// A box-shaped stand-in for the crawler, moved kinematically, for the occlusion and coverage
// tests: the body of the paper's robot (crawler_gazebo default, DESIGN.md) — 0.45 m long,
// 0.44 m wide (two 0.10 m tracks either side of a 0.24 m gap), 0.164 m tall with the robot
// origin R at the pulley axis, 0.082 m above the ground — and a LiDAR on top of it.

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/frames.hpp"
#include "core/point_cloud.hpp"
#include "test_scenes.hpp"

namespace crawlbench::sensors::testing {

inline constexpr double kBodyHalfLength = 0.225;  // m
inline constexpr double kBodyHalfWidth = 0.22;    // m
inline constexpr double kBodyHalfHeight = 0.082;  // m; R at the centre, so the top is z = 0.082
inline constexpr double kAxleHeight = 0.082;      // m, height of R above flat ground

inline RayMesh body_mesh() {
  return box_mesh(core::Vec3(kBodyHalfLength, kBodyHalfWidth, kBodyHalfHeight));
}

/// The LiDAR's mount: `height_above_top_m` above the body's top face, at its centre.
inline core::Pose lidar_mount(double height_above_top_m) {
  return core::make_pose(core::Vec3(0.0, 0.0, kBodyHalfHeight + height_above_top_m), 0, 0, 0);
}

/// Share of the controller's map (±0.8 × ±0.4 m in B, 0.04 m cells, minus the body's
/// footprint) that has a height. Points are in R; the robot is level, so B = R.
/// raw: a cell has a height when a point lies in it. dilated: when the point's Eq. 1 cylinder
/// (±r_p = 0.082 m along x, ±w_f/2 = 0.0455 m along y, Kanazawa et al. 2025 §4.2.1) reaches
/// it — the elevation map the controller actually builds.
enum class Cells { kRaw, kDilated };
inline double map_coverage(const core::PointCloud& cloud, Cells mode = Cells::kRaw) {
  constexpr double kCell = 0.04, kHalfX = 0.8, kHalfY = 0.4;
  constexpr int nx = 40, ny = 20;
  const double rx = mode == Cells::kDilated ? 0.082 : 0.0;
  const double ry = mode == Cells::kDilated ? 0.091 / 2 : 0.0;
  std::vector<char> filled(nx * ny, 0);
  for (const core::Vec3& p : cloud.points_R) {
    if (std::abs(p.x()) >= kHalfX + rx || std::abs(p.y()) >= kHalfY + ry) continue;
    const int i0 = std::max(0, static_cast<int>(std::floor((p.x() - rx + kHalfX) / kCell)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::floor((p.x() + rx + kHalfX) / kCell)));
    const int j0 = std::max(0, static_cast<int>(std::floor((p.y() - ry + kHalfY) / kCell)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::floor((p.y() + ry + kHalfY) / kCell)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) filled[j * nx + i] = 1;
    }
  }
  int cells = 0, covered = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = -kHalfX + (i + 0.5) * kCell, y = -kHalfY + (j + 0.5) * kCell;
      if (std::abs(x) < kBodyHalfLength && std::abs(y) < kBodyHalfWidth) continue;  // footprint
      ++cells;
      covered += filled[j * nx + i];
    }
  }
  return static_cast<double>(covered) / cells;
}

}  // namespace crawlbench::sensors::testing

namespace crawlbench::sensors::testing {

// Flippers of the paper's robot: joints at x = ±0.225, y = ±0.23 (R), 0.29 m long; modelled
// as boxes 0.29 × 0.091 × 0.05 m whose frame F sits at the joint, x along the flipper.
inline constexpr double kFlipperLength = 0.29;
inline constexpr double kFlipperWidth = 0.091;
inline constexpr double kFlipperThickness = 0.05;

/// A flipper's mesh in its own frame F (joint at the origin, pointing along +x of F).
inline RayMesh flipper_mesh() {
  RayMesh m = box_mesh(core::Vec3(kFlipperLength / 2, kFlipperWidth / 2, kFlipperThickness / 2));
  for (core::Vec3& v : m.vertices) v.x() += kFlipperLength / 2;
  return m;
}

/// X_RF of flipper `index` (LF, LB, RF, RB) at angle theta (> 0 raises the tip, Eq. 25).
inline core::Pose flipper_pose_R(int index, double theta_rad) {
  const bool front = index == 0 || index == 2;
  const bool left = index == 0 || index == 1;
  const core::Vec3 joint(front ? 0.225 : -0.225,
                         left ? 0.23 + kFlipperWidth / 2 : -0.23 - kFlipperWidth / 2, 0.0);
  // Front flippers point forward (+x), rear ones backward; raising turns the tip up.
  const double yaw = front ? 0.0 : core::kPi;
  return core::make_pose(joint, 0.0, 0.0, yaw) *
         core::make_pose(core::Vec3::Zero(), 0.0, -theta_rad, 0.0);
}

}  // namespace crawlbench::sensors::testing
