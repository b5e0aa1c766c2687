#include "control/baselines.hpp"

#include <gtest/gtest.h>

namespace crawlbench::control {
namespace {

using core::deg_to_rad;

TEST(FixedController, ReturnsItsAnglesWithinTheLimits) {
  FixedParams p;
  p.angles_rad = {deg_to_rad(10), deg_to_rad(-20), deg_to_rad(90), 0.0};
  FixedController c(p);
  const ControlOutput out = c.tick(ControlInput{});
  EXPECT_DOUBLE_EQ(out.joint_targets_rad[0], deg_to_rad(10));
  EXPECT_DOUBLE_EQ(out.joint_targets_rad[1], deg_to_rad(-20));
  EXPECT_DOUBLE_EQ(out.joint_targets_rad[2], deg_to_rad(70));  // clamped
  EXPECT_EQ(out.mode, Mode::kNone);
  EXPECT_FALSE(out.introspection.map);
}

ControlOutput run(ImuLevelingController& c, double roll, double pitch, double seconds, double& t) {
  ControlOutput out;
  for (int k = 0; k <= static_cast<int>(seconds * 20); ++k, t += 0.05) {
    ControlInput in;
    in.time_s = t;
    in.roll_rad = roll;
    in.pitch_rad = pitch;
    out = c.tick(in);
  }
  return out;
}

TEST(ImuLeveling, NoseUpRaisesFrontAndLowersRearByTheIntegral) {
  ImuLevelingParams p;
  p.leak_per_s = 0.0;
  ImuLevelingController c(p);
  double t = 0.0;
  // Nose up 12°, deadband 2°: rate 1.5 · 10° = 15°/s for 1 s (20 steps of 0.05 s).
  const ControlOutput out = run(c, 0.0, deg_to_rad(-12), 1.0, t);
  EXPECT_NEAR(out.joint_targets_rad[0], deg_to_rad(15), 1e-9);   // LF up
  EXPECT_NEAR(out.joint_targets_rad[2], deg_to_rad(15), 1e-9);   // RF up
  EXPECT_NEAR(out.joint_targets_rad[1], deg_to_rad(-15), 1e-9);  // LB down
  EXPECT_NEAR(out.joint_targets_rad[3], deg_to_rad(-15), 1e-9);  // RB down
}

TEST(ImuLeveling, LeftSideUpRaisesLeftAndLowersRight) {
  ImuLevelingController c(ImuLevelingParams{});
  double t = 0.0;
  const ControlOutput out = run(c, deg_to_rad(10), 0.0, 1.0, t);
  EXPECT_GT(out.joint_targets_rad[0], 0.1);
  EXPECT_GT(out.joint_targets_rad[1], 0.1);
  EXPECT_LT(out.joint_targets_rad[2], -0.1);
  EXPECT_LT(out.joint_targets_rad[3], -0.1);
}

TEST(ImuLeveling, ClampsAndLeaksBackOnLevelGround) {
  ImuLevelingController c(ImuLevelingParams{});
  double t = 0.0;
  ControlOutput out = run(c, 0.0, deg_to_rad(-60), 5.0, t);
  EXPECT_NEAR(out.joint_targets_rad[0], deg_to_rad(70), 1e-12);
  EXPECT_NEAR(out.joint_targets_rad[1], deg_to_rad(-70), 1e-12);
  // Within the deadband: only the leak acts, e^{-0.2·10} ≈ 0.135 of the way left after 10 s.
  out = run(c, deg_to_rad(1), 0.0, 10.0, t);
  EXPECT_LT(out.joint_targets_rad[0], deg_to_rad(70) * 0.2);
  EXPECT_GT(out.joint_targets_rad[0], deg_to_rad(70) * 0.1);
  c.reset();
  EXPECT_EQ(run(c, 0, 0, 0.0, t).joint_targets_rad[0], 0.0);
}

}  // namespace
}  // namespace crawlbench::control
