#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_fixture.hpp"

namespace crawlbench::sim {
namespace {

using testing::crawler;
using testing::start_pose;

TEST(World, FlatGroundSpeed) {
  PhysicsConfig config;
  World world(crawler(), testing::flat(), config, start_pose(-2.0));
  world.advance(0.5);  // settle
  world.set_velocity_command(0.2, 0.0);
  world.advance(2.0);
  const double x0 = world.X_WR().translation().x();
  world.advance(3.0);
  const double v = (world.X_WR().translation().x() - x0) / 3.0;
  std::printf("flat speed %.5f m/s, y %.5f, yaw %.5f, z %.5f, pitch %.5f\n", v,
              world.X_WR().translation().y(), testing::yaw_of(world.X_WR()),
              world.X_WR().translation().z(), testing::pitch_of(world.X_WR()));
  EXPECT_NEAR(v, 0.2, 0.2 * 0.05);
  EXPECT_NEAR(world.twist().v_W.x(), 0.2, 0.01);
  EXPECT_NEAR(world.X_WR().translation().y(), 0.0, 0.01);
}

TEST(World, ZeroCommandDoesNotCreep) {
  PhysicsConfig config;
  World world(crawler(), testing::flat(), config, start_pose());
  world.advance(0.5);
  world.set_velocity_command(0.2, 0.0);
  world.advance(1.0);
  world.set_velocity_command(0.0, 0.0);
  world.advance(0.5);
  const core::Vec3 p0 = world.X_WR().translation();
  const double yaw0 = testing::yaw_of(world.X_WR());
  world.advance(3.0);
  const core::Vec3 p1 = world.X_WR().translation();
  std::printf("creep over 3 s: %.6f m, yaw %.6f rad\n", (p1 - p0).head<2>().norm(),
              testing::yaw_of(world.X_WR()) - yaw0);
  EXPECT_LT((p1 - p0).head<2>().norm(), 1e-3);
  EXPECT_LT(std::abs(testing::yaw_of(world.X_WR()) - yaw0), 1e-3);
}

}  // namespace
}  // namespace crawlbench::sim
