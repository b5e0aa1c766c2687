#include "control/command_source.hpp"

#include <gtest/gtest.h>

namespace crawlbench::control {
namespace {

CommandParams read(const std::string& text) {
  return core::read_config_string(text, "t.yaml", read_command_params);
}

core::Pose pose(double x, double y, double yaw) {
  return core::make_pose(core::Vec3(x, y, 0.1), 0, 0, yaw);
}

TEST(ConstantCommand, IsConstant) {
  auto c = make_command_source(read("type: constant\nv_mps: 0.2\nomega_radps: 0.1\n"));
  EXPECT_EQ(c->name(), "constant");
  const VelocityCommand v = c->command(12.0, pose(1, 2, 3));
  EXPECT_EQ(v.v_mps, 0.2);
  EXPECT_EQ(v.omega_radps, 0.1);
  EXPECT_FALSE(c->finished());
}

TEST(ScheduleCommand, PiecewiseConstantThenStops) {
  auto c =
      make_command_source(read("type: schedule\nsegments:\n  - {duration_s: 2, v_mps: 0.2}\n"
                               "  - {duration_s: 1, v_mps: 0.0, omega_radps: 0.5}\n"));
  EXPECT_EQ(c->command(1.99, pose(0, 0, 0)).v_mps, 0.2);
  EXPECT_EQ(c->command(2.0, pose(0, 0, 0)).omega_radps, 0.5);
  EXPECT_FALSE(c->finished());
  const VelocityCommand after = c->command(3.0, pose(0, 0, 0));
  EXPECT_EQ(after.v_mps, 0.0);
  EXPECT_TRUE(c->finished());
}

TEST(PurePursuit, HoldsALineAndStopsAtTheGoal) {
  auto c =
      make_command_source(read("type: pure_pursuit\nwaypoints_m: [[3, 0]]\nspeed_mps: 0.2\n"
                               "lookahead_m: 0.4\nmax_omega_radps: 1.0\n"));
  // On the line, heading along it: straight.
  VelocityCommand v = c->command(0, pose(0, 0, 0));
  EXPECT_EQ(v.v_mps, 0.2);
  EXPECT_NEAR(v.omega_radps, 0.0, 1e-12);
  // Yawed 10° left of the line: turn right. By hand: the look-ahead point (0.4, 0) seen from
  // the robot is at y_L = −0.4 sin 10°, L = 0.4: ω = v · 2 y_L / L² = −0.2 · 2 sin 10° / 0.4.
  v = c->command(0, pose(0, 0, core::deg_to_rad(10)));
  EXPECT_NEAR(v.omega_radps, -0.2 * 2 * std::sin(core::deg_to_rad(10)) / 0.4, 1e-12);
  // Drifted 0.1 m to the left (y > 0) of the line: steer back right.
  EXPECT_LT(c->command(0, pose(1.0, 0.1, 0)).omega_radps, 0.0);
  // At the goal: stop and report finished.
  v = c->command(0, pose(2.97, 0.0, 0));
  EXPECT_EQ(v.v_mps, 0.0);
  EXPECT_TRUE(c->finished());
  c->reset();
  EXPECT_FALSE(c->finished());
}

TEST(PurePursuit, FollowsWaypointsAroundACorner) {
  PurePursuitParams p;
  p.waypoints_W = {core::Vec2(1, 0), core::Vec2(1, 1)};
  PurePursuitCommand c(p);
  EXPECT_NEAR(c.command(0, pose(0, 0, 0)).omega_radps, 0.0, 1e-12);
  // Near the corner the look-ahead point lies on the second leg, to the left.
  EXPECT_GT(c.command(0, pose(0.9, 0, 0)).omega_radps, 0.1);
  // A simple kinematic run reaches the goal.
  core::Vec3 x(0, 0, 0);  // x, y, yaw
  c.reset();
  for (int k = 0; k < 2000 && !c.finished(); ++k) {
    const VelocityCommand v = c.command(k * 0.01, pose(x[0], x[1], x[2]));
    x[0] += v.v_mps * std::cos(x[2]) * 0.01;
    x[1] += v.v_mps * std::sin(x[2]) * 0.01;
    x[2] += v.omega_radps * 0.01;
  }
  EXPECT_TRUE(c.finished());
  EXPECT_NEAR(x[0], 1.0, 0.1);
  EXPECT_NEAR(x[1], 1.0, 0.06);
}

TEST(CommandParams, Errors) {
  EXPECT_THROW(read("type: spline\n"), core::ConfigError);
  EXPECT_THROW(read("type: schedule\n"), core::ConfigError);
  EXPECT_THROW(read("type: schedule\nsegments: [{duration_s: 0}]\n"), core::ConfigError);
  EXPECT_THROW(read("type: pure_pursuit\nwaypoints_m: [[1, 2, 3]]\n"), core::ConfigError);
  EXPECT_THROW(read("type: constant\nv_mps: 5\n"), core::ConfigError);
  EXPECT_THROW(read("type: constant\nspeed: 0.2\n"), core::ConfigError);
}

}  // namespace
}  // namespace crawlbench::control
