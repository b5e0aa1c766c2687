// Coverage study (slow, opt-in): share of the controller's map with heights after 2 s at
// 0.2 m/s on flat ground, per LiDAR preset, mount height and map source. Prints a table.
#include <gtest/gtest.h>

#include <cstdio>

#include "box_robot.hpp"
#include "sensors/map_source.hpp"

namespace crawlbench::sensors {
namespace {

struct Coverage {
  double single_scan;
  double accumulated;
};

Coverage drive(const std::string& preset, double mount_height) {
  auto device = make_embree_device();
  RayScene scene(device, testing::flat_ground(30.0));
  const int body = scene.add_robot_link(testing::body_mesh());
  const Lidar lidar(lidar_preset(preset), testing::lidar_mount(mount_height));
  LidarMapSource single(lidar);
  AccumulatedLidarMapSource accumulated(lidar, AccumulationConfig{});
  core::Rng rng(1);
  core::PointCloud last_single, last_accumulated;
  for (int tick = 0; tick <= 40; ++tick) {
    const double t = 0.05 * tick;
    const core::Pose X_WR =
        core::make_pose(core::Vec3(0.2 * t, 0.0, testing::kAxleHeight), 0, 0, 0);
    scene.set_robot_link_pose(body, X_WR);
    scene.commit();
    last_single = single.update({t, X_WR, &scene}, rng);
    last_accumulated = accumulated.update({t, X_WR, &scene}, rng);
  }
  return {testing::map_coverage(last_single), testing::map_coverage(last_accumulated)};
}

TEST(CoverageStudy, Fine) {
  for (double h : {0.2, 0.25, 0.3, 0.35, 0.4}) {
    const Coverage c = drive("os0-64", h);
    std::printf("os0-64 %5.2f %6.3f %6.3f\n", h, c.single_scan, c.accumulated);
  }
}

TEST(CoverageStudy, Table) {
  std::printf("preset   mount_above_top_m  lidar  lidar_accumulated\n");
  for (const char* preset : {"os0-64", "os1-64", "vlp16", "mid360"}) {
    for (double h : {0.05, 0.1, 0.2, 0.3, 0.5, 0.8}) {
      const Coverage c = drive(preset, h);
      std::printf("%-8s %17.2f %6.3f %18.3f\n", preset, h, c.single_scan, c.accumulated);
    }
  }
}

}  // namespace
}  // namespace crawlbench::sensors
