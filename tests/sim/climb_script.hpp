#pragma once
// Scripted manoeuvres shared by the climbing tests and the convergence study: open-loop
// flipper scripts driven by the robot's x (no map, no controller; physics only).

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim_fixture.hpp"

namespace crawlbench::sim::testing {

/// What happened in one attempt.
struct ClimbResult {
  bool climbed = false;  ///< origin beyond the edge + 0.45 m and above the step top
  bool diverged = false;
  double final_x = 0.0;  ///< robot origin x at the end, m
  double final_z = 0.0;
  double max_pitch = 0.0;         ///< max |pitch| seen, rad
  double time_s = 0.0;            ///< when climbed (or the time limit)
  std::vector<core::Vec3> trace;  ///< robot origin every 0.1 s
};

enum class Script { kFlat, kFrontRaisedThenLowered };

/// Drives at 0.2 m/s toward a step of `height` at x = edge, from x = edge - 1.2, for at most
/// `limit_s`.
inline ClimbResult climb_step(double height, Script script, const PhysicsConfig& config,
                              double limit_s = 20.0, double edge = 0.9,
                              const robot::RobotModel& model = crawler()) {
  World world(model, step(height, edge), config, start_pose(edge - 1.2));
  world.advance(0.2);
  world.set_velocity_command(0.2, 0.0);
  ClimbResult r;
  const int every = std::max(1, static_cast<int>(std::lround(0.1 / config.dt_s)));
  try {
    while (world.time_s() < limit_s) {
      const core::Pose X = world.X_WR();
      const double x = X.translation().x();
      if (script == Script::kFrontRaisedThenLowered) {
        const double up = core::deg_to_rad(30);
        if (x < edge - 0.40) {
          world.set_flipper_targets({up, 0.0, up, 0.0});  // approach, front raised
        } else if (x < edge - 0.12) {
          const double down = core::deg_to_rad(-20);  // lowered onto the edge
          world.set_flipper_targets({down, 0.0, down, 0.0});
        } else if (x < edge + 0.30) {
          const double push = core::deg_to_rad(-35);  // rear pushes the body over
          world.set_flipper_targets({0.0, push, 0.0, push});
        } else {
          world.set_flipper_targets({0.0, 0.0, 0.0, 0.0});
        }
      }
      world.step();
      r.max_pitch = std::max(r.max_pitch, std::abs(pitch_of(world.X_WR())));
      if (world.step_count() % every == 0) r.trace.push_back(world.X_WR().translation());
      if (world.X_WR().translation().x() > edge + 0.45 &&
          world.X_WR().translation().z() > height + 0.05) {
        r.climbed = true;
        break;
      }
    }
  } catch (const DivergenceError&) {
    r.diverged = true;
  }
  r.final_x = world.X_WR().translation().x();
  r.final_z = world.X_WR().translation().z();
  r.time_s = world.time_s();
  return r;
}

}  // namespace crawlbench::sim::testing
