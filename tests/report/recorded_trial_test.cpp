// Trajectory files, interpolation and forward kinematics of src/report/recorded_trial.cpp.
#include "report/recorded_trial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "batch/records.hpp"

namespace crawlbench::report {
namespace {

namespace fs = std::filesystem;

std::vector<batch::TrajectoryRow> two_rows() {
  batch::TrajectoryRow a, b;
  a.time_s = 1.0;
  a.p_WR = core::Vec3(0, 0, 0.1);
  a.yaw_rad = core::deg_to_rad(170);
  a.joint_angle_rad = {0.1, 0.2, 0.3, 0.4};
  a.mode = "driving";
  b.time_s = 2.0;
  b.p_WR = core::Vec3(1, 0.5, 0.3);
  b.yaw_rad = core::deg_to_rad(-170);  // 20 deg further, across the +-180 seam
  b.joint_angle_rad = {0.3, 0.2, 0.1, 0.0};
  b.mode = "traversing";
  return {a, b};
}

TEST(RecordedTrial, ReadsTheTrajectoryFilesTheHarnessWrites) {
  const auto rows = two_rows();
  const fs::path file = fs::temp_directory_path() / "crawlbench_recorded_trial_test.csv";
  std::ofstream(file) << batch::trajectory_csv(rows);
  const auto back = read_trajectory_csv(file);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[1].time_s, 2.0);
  EXPECT_NEAR(back[1].p_WR.y(), 0.5, 1e-9);
  EXPECT_NEAR(back[0].joint_angle_rad[3], 0.4, 1e-9);
  EXPECT_EQ(back[1].mode, "traversing");
  std::ofstream(file) << "time_s,x_m\n0,1\n";
  EXPECT_THROW(read_trajectory_csv(file), core::FileError);  // columns missing
  fs::remove(file);
}

TEST(RecordedTrial, DebrisIsWhereItsLastRecordedMovePutIt) {
  auto rows = two_rows();
  const core::Pose X_moved = core::make_pose(core::Vec3(3, 1, 0.2), 0.1, 0.2, 0.3);
  rows[1].moved_debris.push_back({1, X_moved});
  const fs::path file = fs::temp_directory_path() / "crawlbench_recorded_trial_test.debris.csv";
  std::ofstream(file) << batch::debris_track_csv(rows);
  const auto track = read_debris_track_csv(file);
  fs::remove(file);
  ASSERT_EQ(track.size(), 1u);
  EXPECT_DOUBLE_EQ(track[0].time_s, 2.0);
  EXPECT_TRUE(track[0].pose.X_WP.isApprox(X_moved, 1e-8));
  EXPECT_EQ(batch::debris_track_csv(two_rows()), "") << "no moves, no file";

  terrain::TerrainMesh terrain;
  terrain.loose_pieces.resize(2);
  terrain.loose_pieces[0].X_WP = core::make_pose(core::Vec3(1, 0, 0.05), 0, 0, 0);
  terrain.loose_pieces[1].X_WP = core::make_pose(core::Vec3(2, 0, 0.05), 0, 0, 0);
  const auto before = debris_poses_at(terrain, track, 1.99);
  const auto after = debris_poses_at(terrain, track, 2.0);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_TRUE(before[1].isApprox(terrain.loose_pieces[1].X_WP)) << "at its start until it moved";
  EXPECT_TRUE(after[1].isApprox(track[0].pose.X_WP));
  EXPECT_TRUE(after[0].isApprox(terrain.loose_pieces[0].X_WP));
}

TEST(RecordedTrial, InterpolatesBetweenRowsAndWrapsYaw) {
  const auto rows = two_rows();
  const auto mid = state_at(rows, 1.5);
  EXPECT_NEAR(mid.p_WR.x(), 0.5, 1e-12);
  EXPECT_NEAR(mid.p_WR.z(), 0.2, 1e-12);
  // Half way from 170 to -170 deg the short way round is 180 deg (not 0).
  EXPECT_NEAR(std::abs(core::wrap_angle(mid.yaw_rad)), core::deg_to_rad(180), 1e-9);
  EXPECT_NEAR(mid.joint_angle_rad[0], 0.2, 1e-12);
  EXPECT_EQ(mid.mode, "driving");                        // the earlier row's
  EXPECT_NEAR(state_at(rows, -5).p_WR.x(), 0.0, 1e-12);  // clamped
  EXPECT_NEAR(state_at(rows, 9).p_WR.x(), 1.0, 1e-12);
}

TEST(RecordedTrial, LinkPosesFollowTheRecordedBaseAndFlipperAngles) {
  const robot::RobotModel model =
      robot::load_robot(CRAWLBENCH_SOURCE_DIR "/assets/crawler/robot.yaml");
  batch::TrajectoryRow row;
  row.p_WR = core::Vec3(2.0, -1.0, 0.3);
  row.yaw_rad = core::kPi / 2;
  row.joint_angle_rad = {0.5, 0.0, 0.0, 0.0};
  const auto X_WL = link_poses_W(model, row);
  ASSERT_EQ(X_WL.size(), model.links.size());
  EXPECT_TRUE(X_WL[model.root_link].translation().isApprox(row.p_WR, 1e-12));
  // The LF flipper link turned 0.5 rad about its joint axis relative to the zero pose.
  const int lf = model.joints[model.flipper_joints[0]].child_link;
  batch::TrajectoryRow zero = row;
  zero.joint_angle_rad = {0, 0, 0, 0};
  const auto X0 = link_poses_W(model, zero);
  const double turned = Eigen::AngleAxisd(X0[lf].linear().transpose() * X_WL[lf].linear()).angle();
  EXPECT_NEAR(turned, 0.5, 1e-9);
  // The joint (link origin) stays where it was; its x in R (about +0.225) is along W's +y.
  EXPECT_TRUE(X0[lf].translation().isApprox(X_WL[lf].translation(), 1e-12));
  EXPECT_GT(X_WL[lf].translation().y(), row.p_WR.y() + 0.1);
}

}  // namespace
}  // namespace crawlbench::report
