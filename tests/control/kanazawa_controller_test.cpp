#include "control/kanazawa_controller.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "../perception/synthetic_terrain.hpp"

namespace crawlbench::control {
namespace {

using core::deg_to_rad;
using core::rad_to_deg;
using core::Vec3;

/// One tick of a fresh controller on a height field, the robot level at the origin with its
/// pulley axes at r_p above the ground height `ground_z`, driving at 0.2 m/s.
ControlOutput tick_on(KanazawaController& controller,
                      const std::function<double(double, double)>& h, double ground_z = 0.0,
                      double omega = 0.0) {
  const core::Pose X_WR = core::make_pose(Vec3(0, 0, ground_z + 0.082), 0, 0, 0);
  const core::PointCloud cloud = test::height_field_cloud(h, X_WR);
  ControlInput in;
  in.time_s = 1.0;
  in.cloud = &cloud;
  in.command = {0.2, omega};
  return controller.tick(in);
}

TEST(KanazawaController, FlatGroundDrivesWithFlippersFlat) {
  KanazawaController c{KanazawaParams{}};
  const ControlOutput out = tick_on(c, [](double, double) { return 0.0; });
  EXPECT_EQ(out.mode, Mode::kDriving);
  for (double t : out.joint_targets_rad) EXPECT_NEAR(rad_to_deg(t), 0.0, 1e-9);
  EXPECT_NEAR(out.introspection.target.pitch_rad, 0.0, 1e-9);
  EXPECT_NEAR(out.introspection.target.p_B.z(), 0.0, 1e-9);
  ASSERT_TRUE(out.introspection.map);
  EXPECT_FALSE(out.belt_speed_override_mps.has_value());
}

// A 0.2 m step 0.30 m ahead of the robot's centre (0.075 m ahead of the front joints). At
// 0.35 m the predicted centre's h_ref is 0.048 m above h_med, just under d_th_trav = 0.05, and
// the robot still drives: the mode switches a few centimetres later.
TEST(KanazawaController, BeforeAStepItTraversesLiftsTheFrontAndPushesTheRear) {
  KanazawaController c{KanazawaParams{}};
  const ControlOutput out = tick_on(c, [](double x, double) { return x >= 0.30 ? 0.2 : 0.0; });
  EXPECT_EQ(out.mode, Mode::kTraversing);
  // Eq. 16: nose up towards the step; Eq. 17 raises the body.
  EXPECT_LT(rad_to_deg(out.introspection.target.raw_pitch_rad), -10.0);
  EXPECT_GT(out.introspection.target.p_B.z(), out.introspection.reference.center_B.z());
  EXPECT_GT(rad_to_deg(out.joint_targets_rad[0]), 20.0);  // LF up to the edge
  EXPECT_GT(rad_to_deg(out.joint_targets_rad[2]), 20.0);  // RF
  EXPECT_LT(rad_to_deg(out.joint_targets_rad[1]), 0.0);   // LB pushes the raised body
  EXPECT_NEAR(out.joint_targets_rad[0], out.joint_targets_rad[2], 1e-9);
}

// A 0.3 m drop 0.25 m ahead of the centre. The dilated edge (r_p beyond the real one) is
// where the front flippers reach down to (−50° here); a drop at 0.35 m only tilts them −5°,
// as they follow the dilated top surface until it ends.
TEST(KanazawaController, OverADropTheFrontFlippersLower) {
  KanazawaController c{KanazawaParams{}};
  const ControlOutput out = tick_on(
      c, [](double x, double) { return x >= 0.25 ? 0.0 : 0.3; }, 0.3);
  EXPECT_LT(rad_to_deg(out.joint_targets_rad[0]), -30.0);
  EXPECT_LT(rad_to_deg(out.joint_targets_rad[2]), -30.0);
  EXPECT_GT(rad_to_deg(out.joint_targets_rad[1]), -10.0);
}

// The oblique step of the paper's Fig. 11: its edge turned 45° so that the right side meets it
// first. RF must rise before (here: more than) LF.
TEST(KanazawaController, ObliqueStepRaisesRightFrontFirst) {
  const auto oblique = [](double x, double y) { return x >= 0.55 + y ? 0.3 : 0.0; };
  KanazawaController c{KanazawaParams{}};
  const ControlOutput out = tick_on(c, oblique);
  EXPECT_GT(rad_to_deg(out.joint_targets_rad[2]), rad_to_deg(out.joint_targets_rad[0]) + 10.0);
  KanazawaController sync{KanazawaParams{}, KanazawaController::Variant::kSynchronized2d};
  const ControlOutput s = tick_on(sync, oblique);
  EXPECT_EQ(sync.name(), "synchronized_2d");
  EXPECT_EQ(s.joint_targets_rad[0], s.joint_targets_rad[2]);
  EXPECT_EQ(s.joint_targets_rad[1], s.joint_targets_rad[3]);
  EXPECT_EQ(s.introspection.target.roll_rad, 0.0);
}

TEST(KanazawaController, TurningRotatesTheTargetPose) {
  KanazawaController c{KanazawaParams{}};
  const ControlOutput out = tick_on(
      c, [](double, double) { return 0.0; }, 0.0, 0.5);
  EXPECT_NEAR(out.introspection.target.yaw_rad, 0.5 * 0.05, 1e-12);
  EXPECT_GT(out.introspection.reference.center_B.y(), 0.0);
}

TEST(KanazawaController, SmoothsTowardsTheRawTargetAndResets) {
  KanazawaController c{KanazawaParams{}};
  const auto step = [](double x, double) { return x >= 0.30 ? 0.2 : 0.0; };
  const ControlOutput first = tick_on(c, step);
  // Eq. 22 from θ_prev = the measured pitch (0): 0.1·θ'.
  EXPECT_NEAR(first.introspection.target.pitch_rad, 0.1 * first.introspection.target.raw_pitch_rad,
              1e-12);
  const ControlOutput second = tick_on(c, step);
  EXPECT_NEAR(
      second.introspection.target.pitch_rad,
      0.1 * second.introspection.target.raw_pitch_rad + 0.9 * first.introspection.target.pitch_rad,
      1e-12);
  c.reset();
  const ControlOutput again = tick_on(c, step);
  EXPECT_NEAR(again.introspection.target.pitch_rad, first.introspection.target.pitch_rad, 1e-12);
}

TEST(KanazawaController, WithoutACloudItHoldsItsTargets) {
  KanazawaController c{KanazawaParams{}};
  ControlInput in;
  in.joint_angles_rad = {0.1, 0.2, 0.3, 0.4};
  EXPECT_EQ(c.tick(in).joint_targets_rad, in.joint_angles_rad);
  const ControlOutput out = tick_on(c, [](double x, double) { return x >= 0.30 ? 0.2 : 0.0; });
  EXPECT_EQ(c.tick(in).joint_targets_rad, out.joint_targets_rad);
}

// A cloud without points near the robot (a body-mounted LiDAR sees no ground within about
// 0.8 m): no flipper search touches and every search crosses cells without data, so the
// flippers hold (the measured angles on the first tick, then their previous targets) rather
// than going to the lowest angle of Algorithm 1 line 2.
TEST(KanazawaController, UnknownTerrainHoldsTheFlippersInsteadOfLoweringThem) {
  KanazawaController c{KanazawaParams{}};
  const core::PointCloud empty;
  ControlInput in;
  in.time_s = 1.0;
  in.cloud = &empty;
  in.command = {0.2, 0.0};
  in.joint_angles_rad = {0.1, -0.2, 0.3, -0.4};
  const ControlOutput first = c.tick(in);
  EXPECT_EQ(first.joint_targets_rad, in.joint_angles_rad);
  for (const FlipperSearchResult& f : first.introspection.flippers) {
    EXPECT_FALSE(f.contact);
    EXPECT_TRUE(f.unknown);
  }
  in.joint_angles_rad = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(c.tick(in).joint_targets_rad, first.joint_targets_rad);
}

TEST(KanazawaController, DwellHoldsTheModeAfterASwitch) {
  KanazawaParams p;
  p.pose_control.mode_min_dwell_s = 2.0;
  KanazawaController c{p};
  const auto step = [](double x, double) { return x >= 0.30 ? 0.2 : 0.0; };
  const auto flat = [](double, double) { return 0.0; };
  EXPECT_EQ(tick_on(c, step).mode, Mode::kTraversing);
  EXPECT_EQ(tick_on(c, flat).mode, Mode::kTraversing);  // same time stamp: within the dwell
  KanazawaController paper{KanazawaParams{}};
  EXPECT_EQ(tick_on(paper, step).mode, Mode::kTraversing);
  EXPECT_EQ(tick_on(paper, flat).mode, Mode::kDriving);
}

TEST(KanazawaController, RobotGeometryFromTheInputOverridesTheConfig) {
  // R's origin 5 cm above the pulley axes: with joint_centre_R given, flat ground still reads 0.
  KanazawaController c{KanazawaParams{}};
  const core::Pose X_WR = core::make_pose(Vec3(0, 0, 0.132), 0, 0, 0);
  const core::PointCloud cloud = test::height_field_cloud([](double, double) { return 0.0; }, X_WR);
  Kinematics k;
  k.joint_centre_R = Vec3(0, 0, -0.05);
  ControlInput in;
  in.cloud = &cloud;
  in.command = {0.2, 0.0};
  in.kinematics = &k;
  const ControlOutput out = c.tick(in);
  for (double t : out.joint_targets_rad) EXPECT_NEAR(t, 0.0, 1e-9);
  EXPECT_NEAR(out.introspection.target.p_B.z(), 0.0, 1e-9);
  // Without it the map reads −5 cm under the robot: every height of Eqs. 14-19 is off by that.
  KanazawaController d{KanazawaParams{}};
  in.kinematics = nullptr;
  EXPECT_NEAR(d.tick(in).introspection.target.p_B.z(), -0.05, 1e-9);
}

}  // namespace
}  // namespace crawlbench::control
