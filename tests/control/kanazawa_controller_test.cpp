#include "control/kanazawa_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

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

// Mid-flight on 0.2 m / 45° stairs (robot pitched 45° nose up, pulley axes r_p off the line
// through the nosings), over one stair period: in driving mode the target pitch follows the
// flight (the paper: driving-mode pitch ≈ 45°). Eq. 15 on one cell switches to traversing at
// some positions of each stair (the chatter that mode_min_dwell_s/mode_hysteresis_m address).
TEST(KanazawaController, StairsMidFlightDrivingPitchFollowsTheSlope) {
  const double x0 = -2.0;  // the flight started 2 m behind
  const auto stairs = [&](double x, double) {
    return x <= x0 ? 0.0 : 0.2 * std::ceil((x - x0) / 0.2 - 1e-12);
  };
  int driving = 0, positions = 0;
  for (int k = 0; k < 10; ++k, ++positions) {
    const double x = -0.1 + 0.02 * k;
    const double pitch = -core::kPi / 4;
    const core::Pose X_WR =
        core::make_pose(Vec3(x, 0, x - x0 + 0.2 + 0.082 * std::sqrt(2.0)), 0, pitch, 0);
    const core::PointCloud cloud = test::height_field_cloud(stairs, X_WR);
    KanazawaController c{KanazawaParams{}};
    ControlInput in;
    in.cloud = &cloud;
    in.pitch_rad = pitch;
    in.command = {0.2, 0.0};
    const ControlOutput out = c.tick(in);
    if (out.mode == Mode::kDriving) {
      ++driving;
      EXPECT_NEAR(rad_to_deg(out.introspection.target.raw_pitch_rad), -45.0, 5.0) << x;
    }
  }
  EXPECT_GE(driving, positions / 2);
  EXPECT_LT(driving, positions);  // Eq. 15 as printed switches within one stair
}

// The optional mode deviations on the same flight, driven through one stair in time order
// (0.02 m per 0.05 s tick): the paper's Eq. 15 switches several times within the stair; a
// 0.5 s dwell holds the first switch; hysteresis leaves traversing later.
TEST(KanazawaController, DwellAndHysteresisReduceModeSwitchesOnStairs) {
  const double x0 = -2.0;
  const auto stairs = [&](double x, double) {
    return x <= x0 ? 0.0 : 0.2 * std::ceil((x - x0) / 0.2 - 1e-12);
  };
  const double pitch = -core::kPi / 4;
  std::vector<core::PointCloud> clouds;
  for (int k = 0; k < 11; ++k) {
    const double x = -0.1 + 0.02 * k;
    clouds.push_back(test::height_field_cloud(
        stairs, core::make_pose(Vec3(x, 0, x - x0 + 0.2 + 0.082 * std::sqrt(2.0)), 0, pitch, 0)));
  }
  const auto switches = [&](const KanazawaParams& params) {
    KanazawaController c{params};
    int n = 0;
    Mode last = Mode::kNone;
    for (size_t k = 0; k < clouds.size(); ++k) {
      ControlInput in;
      in.time_s = 0.05 * static_cast<double>(k);
      in.cloud = &clouds[k];
      in.pitch_rad = pitch;
      in.command = {0.2, 0.0};
      const Mode mode = c.tick(in).mode;
      if (last != Mode::kNone && mode != last) ++n;
      last = mode;
    }
    return n;
  };
  KanazawaParams dwell, hysteresis;
  dwell.pose_control.mode_min_dwell_s = 0.5;
  hysteresis.pose_control.mode_hysteresis_m = 0.03;
  const int paper = switches(KanazawaParams{});
  EXPECT_GE(paper, 3);
  EXPECT_LE(switches(dwell), 1);
  EXPECT_LT(switches(hysteresis), paper);
}

// flipper_pose: measured places the flippers at the measured attitude and current height. On
// flat ground with the body measured 10° nose down, the front joints sit 0.039 m below the
// dilated ground: the shortest searched point (l' = 0.15) touches up to 0.15 sin θ ≤ 0.044,
// θ ≤ 17°, so 15° from B, joint +25°. The rear joints are 0.039 m above it and reach down:
// 0.29 sin θ ≤ −0.034 at −10° from B, joint −20°.
TEST(KanazawaController, MeasuredFlipperPoseUsesTheImu) {
  KanazawaParams p;
  p.pose_control.flipper_pose = FlipperPose::kMeasured;
  KanazawaController c{p};
  const double pitch = core::deg_to_rad(10);
  // The cloud as seen from the pitched body, its joint centre at the pulley-axis height.
  const core::PointCloud cloud = test::height_field_cloud(
      [](double, double) { return 0.0; }, core::make_pose(Vec3(0, 0, 0.082), 0, pitch, 0));
  ControlInput in;
  in.cloud = &cloud;
  in.pitch_rad = pitch;
  const ControlOutput out = c.tick(in);
  EXPECT_NEAR(rad_to_deg(out.joint_targets_rad[0]), 25.0, 1e-6);
  EXPECT_NEAR(rad_to_deg(out.joint_targets_rad[1]), -20.0, 1e-6);
}

TEST(KanazawaController, SameInputsGiveBitIdenticalOutputs) {
  const auto oblique = [](double x, double y) { return x >= 0.5 + y ? 0.3 : 0.0; };
  const core::PointCloud cloud =
      test::height_field_cloud(oblique, core::make_pose(Vec3(0, 0, 0.082), 0.02, -0.05, 0.3));
  ControlInput in;
  in.cloud = &cloud;
  in.roll_rad = 0.02;
  in.pitch_rad = -0.05;
  in.command = {0.2, 0.1};
  KanazawaController a{KanazawaParams{}}, b{KanazawaParams{}};
  for (int k = 0; k < 3; ++k, in.time_s += 0.05) {
    const ControlOutput oa = a.tick(in), ob = b.tick(in);
    EXPECT_EQ(oa.joint_targets_rad, ob.joint_targets_rad);
    EXPECT_EQ(oa.introspection.target.pitch_rad, ob.introspection.target.pitch_rad);
    EXPECT_EQ(oa.introspection.target.p_B, ob.introspection.target.p_B);
    EXPECT_EQ(oa.mode, ob.mode);
  }
}

}  // namespace
}  // namespace crawlbench::control
