// Worlds share nothing: four worlds on two threads give bit-identical trajectories to the same
#include <cstring>
// four run one after another.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "sim_fixture.hpp"

namespace crawlbench::sim {
namespace {

using testing::crawler;

/// Runs scenario `k` for 2 s and returns every step's pose, twist and flipper angles.
std::vector<double> run_scenario(int k) {
  PhysicsConfig config;
  terrain::TerrainMesh terrain;
  switch (k) {
    case 0:
      terrain = testing::flat();
      break;
    case 1:
      terrain = testing::ramp(core::deg_to_rad(25), 0.3);
      break;
    case 2:
      terrain = testing::step(0.2, 0.5);
      break;
    default:
      terrain = testing::rubble();
      break;
  }
  World world(crawler(), terrain, config, testing::start_pose(-0.2));
  world.set_velocity_command(0.2, k == 0 ? 0.4 : 0.0);
  world.set_flipper_targets({0.3 * (k % 2), -0.1 * k, 0.2, 0.0});
  std::vector<double> out;
  for (int i = 0; i < 1000; ++i) {
    world.step();
    const core::Pose X = world.X_WR();
    for (int r = 0; r < 3; ++r) {
      out.push_back(X.translation()[r]);
      for (int c = 0; c < 3; ++c) out.push_back(X.linear()(r, c));
    }
    const Twist t = world.twist();
    for (int r = 0; r < 3; ++r) out.push_back(t.v_W[r]), out.push_back(t.w_W[r]);
    for (const auto& s : world.flipper_states())
      out.push_back(s.angle_rad), out.push_back(s.torque_Nm);
    out.push_back(static_cast<double>(world.contacts().size()));
  }
  return out;
}

TEST(Determinism, FourWorldsOnTwoThreadsMatchSequential) {
  crawler();  // load the model once before threads start
  std::vector<std::vector<double>> sequential(4), parallel(4);
  for (int k = 0; k < 4; ++k) sequential[k] = run_scenario(k);
  std::thread a([&] {
    parallel[0] = run_scenario(0);
    parallel[2] = run_scenario(2);
  });
  std::thread b([&] {
    parallel[3] = run_scenario(3);
    parallel[1] = run_scenario(1);
  });
  a.join();
  b.join();
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(sequential[k].size(), parallel[k].size());
    size_t mismatches = 0;
    for (size_t i = 0; i < sequential[k].size(); ++i) {
      // Bit-identical, not approximately equal.
      mismatches += std::memcmp(&sequential[k][i], &parallel[k][i], sizeof(double)) != 0;
    }
    EXPECT_EQ(mismatches, 0u) << "scenario " << k;
  }
  // The scenarios are really different (the comparison is not vacuous).
  EXPECT_NE(sequential[0], sequential[1]);
}

}  // namespace
}  // namespace crawlbench::sim
