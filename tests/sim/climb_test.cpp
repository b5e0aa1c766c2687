// Slopes and steps (physics only: flippers scripted, no controller). Acceptance of issue 3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "climb_script.hpp"

namespace crawlbench::sim {
namespace {

using testing::crawler;

/// The robot resting on a plane rising at `angle` from x = 0.6 (foot), `d` metres up the slope.
core::Pose on_slope(double angle, double d) {
  const double x0 = 0.6;
  const core::Vec3 surface(x0 + d * std::cos(angle), 0.0, d * std::sin(angle));
  const core::Vec3 normal(-std::sin(angle), 0.0, std::cos(angle));
  return core::make_pose(surface + normal * testing::kRestHeight, 0.0, -angle, 0.0);
}

/// Distance travelled up the slope in `seconds` at 0.2 m/s, starting at rest on it.
double progress_on_slope(double angle_deg, double mu, double seconds = 3.0) {
  PhysicsConfig config;
  config.belt_friction = mu;
  const double angle = core::deg_to_rad(angle_deg);
  World world(crawler(), testing::ramp(angle, 0.6, 2.5), config, on_slope(angle, 0.9));
  world.advance(0.3);
  const core::Vec3 p0 = world.X_WR().translation();
  world.set_velocity_command(0.2, 0.0);
  world.advance(seconds);
  const core::Vec3 d = world.X_WR().translation() - p0;
  return d.x() * std::cos(angle) + d.z() * std::sin(angle);
}

TEST(Climb, Real25DegreeRampIsClimbedFromTheFlat) {
  PhysicsConfig config;  // belt mu 0.8
  const double angle = core::deg_to_rad(25);
  const double height = 0.5;
  World world(crawler(), testing::ramp(angle, 0.6, height), config, testing::start_pose(-0.4));
  world.advance(0.2);
  world.set_velocity_command(0.2, 0.0);
  double t_top = -1;
  while (world.time_s() < 15.0) {
    world.step();
    if (world.X_WR().translation().z() > height + 0.05 && t_top < 0) t_top = world.time_s();
  }
  // Path: 1.0 m flat + 1.18 m of slope + the plateau; at 0.2 m/s the origin is on top (and
  // r_p above it) after about (1.0 + 1.18 + 0.2) / 0.2 = 12 s.
  std::printf("25 deg ramp: on top at t = %.2f s, final x %.3f z %.3f\n", t_top,
              world.X_WR().translation().x(), world.X_WR().translation().z());
  EXPECT_GT(t_top, 0.0);
  EXPECT_LT(t_top, 14.0);
}

TEST(Climb, SlopeSpeedBelowAndAboveFrictionAngle) {
  // atan(0.8) = 38.66 deg. Below it the belts hold the slope and climb at nearly the command;
  // steeper than atan(mu) + 3 deg the robot stalls or slides back.
  const double v25 = progress_on_slope(25, 0.8) / 3.0;
  const double v35 = progress_on_slope(35, 0.8) / 3.0;
  const double v42 = progress_on_slope(42, 0.8) / 3.0;
  const double v50 = progress_on_slope(50, 0.8) / 3.0;
  std::printf(
      "speed up the slope at mu 0.8: 25 deg %.4f, 35 deg %.4f, 42 deg %.4f, "
      "50 deg %.4f m/s\n",
      v25, v35, v42, v50);
  EXPECT_NEAR(v25, 0.2, 0.01);
  EXPECT_GT(v35, 0.15);
  EXPECT_LT(v42, 0.02);
  EXPECT_LT(v50, 0.0);
  // With more friction the same 42 deg slope is climbed: it is the friction that limits.
  EXPECT_GT(progress_on_slope(42, 1.2) / 3.0, 0.15);
}

TEST(Climb, ScriptedFlippersClimbA20cmStep) {
  PhysicsConfig config;
  const auto r = testing::climb_step(0.20, testing::Script::kFrontRaisedThenLowered, config);
  std::printf("0.20 m step, scripted flippers: climbed %d at t %.2f s, max pitch %.1f deg\n",
              r.climbed, r.time_s, core::rad_to_deg(r.max_pitch));
  EXPECT_TRUE(r.climbed);
  EXPECT_FALSE(r.diverged);
  EXPECT_LT(r.max_pitch, core::deg_to_rad(45));
}

TEST(Climb, FlatFlippersFailOn30cmAndHigherSteps) {
  PhysicsConfig config;
  for (double h : {0.30, 0.40}) {
    const auto r = testing::climb_step(h, testing::Script::kFlat, config, 12.0);
    std::printf("%.2f m step, flippers flat: climbed %d, stalled at x %.3f (edge 0.9)\n", h,
                r.climbed, r.final_x);
    EXPECT_FALSE(r.climbed) << h;
    EXPECT_FALSE(r.diverged) << h;
    EXPECT_LT(r.final_z, h) << h;  // never got its origin above the step top
  }
}

}  // namespace
}  // namespace crawlbench::sim
