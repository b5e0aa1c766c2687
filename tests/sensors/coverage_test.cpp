// Coverage of the controller's map on flat ground at 0.2 m/s, with the default sensor (os0-64)
// on top of a box-shaped robot driven kinematically. The numbers are printed for the note.
#include <gtest/gtest.h>

#include <cstdio>

#include "box_robot.hpp"
#include "sensors/map_source.hpp"

namespace crawlbench::sensors {
namespace {

// The default sensor's mount for these tests: 0.25 m above the body's top face, at its centre
// (0.414 m above the ground). The best of the mount heights in coverage_study; lower, the body
// hides more of the ground beside it; higher, the ±45° field of view misses the near ground.
constexpr double kMountAboveTop = 0.25;

struct DriveResult {
  core::PointCloud single;       // `lidar` at the end
  core::PointCloud accumulated;  // `lidar_accumulated` at the end
};

DriveResult drive(double duration_s, double horizon_s, double voxel_size_m) {
  RayScene scene(make_embree_device("threads=1"), testing::flat_ground(30.0));
  const int body = scene.add_robot_link(testing::body_mesh());
  const Lidar lidar(LidarConfig{}, testing::lidar_mount(kMountAboveTop));
  AccumulationConfig accumulation;
  accumulation.horizon_s = horizon_s;
  accumulation.voxel_size_m = voxel_size_m;
  LidarMapSource single(lidar);
  AccumulatedLidarMapSource accumulated(lidar, accumulation);
  core::Rng rng(11);
  DriveResult run;
  const int ticks = static_cast<int>(std::lround(duration_s * 20.0));
  for (int tick = 0; tick <= ticks; ++tick) {  // control at 20 Hz
    const double t = 0.05 * tick;
    const core::Pose X_WR =
        core::make_pose(core::Vec3(0.2 * t, 0.0, testing::kAxleHeight), 0, 0, 0);
    scene.set_robot_link_pose(body, X_WR);
    scene.commit();
    run.single = single.update({t, X_WR, &scene}, rng);
    run.accumulated = accumulated.update({t, X_WR, &scene}, rng);
  }
  return run;
}

TEST(Coverage, AccumulatedLidarCoversTheControllersMapAfterTwoSeconds) {
  const DriveResult run = drive(2.0, 2.0, 0.0);
  using testing::Cells;
  const double acc_dilated = testing::map_coverage(run.accumulated, Cells::kDilated);
  const double acc_raw = testing::map_coverage(run.accumulated, Cells::kRaw);
  const double one_dilated = testing::map_coverage(run.single, Cells::kDilated);
  const double one_raw = testing::map_coverage(run.single, Cells::kRaw);
  std::printf("coverage after 2 s at 0.2 m/s, os0-64 %.2f m above the body top:\n", kMountAboveTop);
  std::printf("  lidar_accumulated (2 s): dilated map %.3f, raw cells %.3f\n", acc_dilated,
              acc_raw);
  std::printf("  lidar (one scan):        dilated map %.3f, raw cells %.3f\n", one_dilated,
              one_raw);
  // The controller's elevation map is built from the Eq. 1-dilated cloud.
  EXPECT_GE(acc_dilated, 0.90);
  // Raw cells: the ground the body hid at the start (behind and beside it) is not seen again
  // within 0.4 m of travel; measured 0.895. Pinned so a regression shows.
  EXPECT_GE(acc_raw, 0.85);
  EXPECT_LT(one_raw, acc_raw);
  EXPECT_LT(one_dilated, acc_dilated);
}

TEST(Coverage, VoxelFusionKeepsTheCoverage) {
  // The default fusion into 0.02 m voxels (a tenth of the points) must not lose map cells.
  const DriveResult run = drive(2.0, 2.0, AccumulationConfig{}.voxel_size_m);
  using testing::Cells;
  const double dilated = testing::map_coverage(run.accumulated, Cells::kDilated);
  const double raw = testing::map_coverage(run.accumulated, Cells::kRaw);
  std::printf("  lidar_accumulated (2 s, 0.02 m voxels, %zu points): dilated map %.3f, raw %.3f\n",
              run.accumulated.points_R.size(), dilated, raw);
  EXPECT_GE(dilated, 0.90);
  EXPECT_GE(raw, 0.85);
}

TEST(Coverage, RawCellsAreAllSeenOnceTheRobotHasDrivenPastItsShadow) {
  // 0.8 m of travel exceeds the 0.75 m-long shadow of the body: every raw cell gets a point.
  const DriveResult run = drive(4.0, 4.0, 0.0);
  const double raw = testing::map_coverage(run.accumulated, testing::Cells::kRaw);
  std::printf("  lidar_accumulated after 4 s (4 s horizon): raw cells %.3f\n", raw);
  EXPECT_GE(raw, 0.99);
}

}  // namespace
}  // namespace crawlbench::sensors
