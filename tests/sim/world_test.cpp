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

// A start at full speed, with the belt acceleration limit out of the way: the belts accelerate
// the robot with what friction gives (mu g), unless the drive's force limit is lower.
double launch_acceleration(double belt_force_limit_N) {
  robot::RobotModel model = crawler();
  model.config.belt_acceleration_limit_mps2 = 1000.0;
  model.config.belt_force_limit_N = belt_force_limit_N;
  PhysicsConfig config;
  config.belt_friction = 1.0;
  World world(model, testing::flat(), config, start_pose(-2.0));
  world.advance(0.5);  // settle
  world.set_velocity_command(1.0, 0.0);
  world.advance(0.002);  // the contacts carry the new speed's impulses from here on
  const double v0 = world.twist().v_W.x();
  world.advance(0.03);
  return (world.twist().v_W.x() - v0) / 0.03;
}

TEST(World, TheBeltDriveForceLimitCapsTraction) {
  const double mass_kg = [] {
    PhysicsConfig config;
    return World(crawler(), testing::flat(), config, start_pose()).robot_mass_kg();
  }();
  const double unlimited = launch_acceleration(1e6);
  const double limited = launch_acceleration(100.0);
  std::printf(
      "launch acceleration %.2f m/s^2 (mu g = 9.81), with 100 N a side %.2f (2F/m = %.2f)\n",
      unlimited, limited, 200.0 / mass_kg);
  EXPECT_GT(unlimited, 0.7 * 9.81) << "friction-limited: mu g";
  EXPECT_NEAR(limited, 200.0 / mass_kg, 0.15 * 200.0 / mass_kg) << "two sides of 100 N";
}

TEST(World, SolverRowOrderReachesTheSolver) {
  // With rigid contacts a spin in place rests on an indeterminate support, whose solution the
  // row order decides (src/sim/README.md): the yaw after 3 s differs between the orders by
  // 0.02 rad.
  auto spin_yaw = [](SolverRowOrder order) {
    PhysicsConfig config;
    config.contact_model = ContactModel::kRigid;
    config.solver_row_order = order;
    World world(crawler(), testing::flat(), config, start_pose());
    world.set_velocity_command(0.0, 0.5);
    world.advance(3.0);
    return testing::yaw_of(world.X_WR());
  };
  const double normals_first = spin_yaw(SolverRowOrder::kNormalsFirst);
  const double interleaved = spin_yaw(SolverRowOrder::kInterleaved);
  std::printf("spin yaw after 3 s: normals first %.4f, interleaved %.4f rad\n", normals_first,
              interleaved);
  EXPECT_GT(std::abs(interleaved - normals_first), 0.01);
  EXPECT_NEAR(interleaved, 0.55, 0.05);  // the commanded 1.5 rad less the belts' skid
}

PhysicsConfig compliant_config() {
  PhysicsConfig config;
  config.contact_model = ContactModel::kCompliant;
  config.split_impulse = false;
  return config;
}

TEST(World, CompliantContactsCarryTheWeightOnTheirSprings) {
  // At rest each contact point's spring holds k x depth: together the weight. (Bullet's
  // stiffness under split impulse carried 1.3 times the weight: src/sim/README.md.)
  const PhysicsConfig config = compliant_config();
  World world(crawler(), testing::flat(), config, start_pose());
  world.advance(2.0);
  double spring_N = 0.0, impulse_N = 0.0;
  for (const Contact& c : world.contacts()) {
    spring_N += config.contact_stiffness_N_per_m * std::max(0.0, c.depth_m);
    impulse_N += c.normal_impulse_Ns / config.dt_s;
  }
  const double weight_N = world.robot_mass_kg() * config.gravity_mps2;
  std::printf("at rest on %zu points: springs %.1f N, normal forces %.1f N, weight %.1f N\n",
              world.contacts().size(), spring_N, impulse_N, weight_N);
  EXPECT_NEAR(spring_N, weight_N, 0.02 * weight_N);
  EXPECT_NEAR(impulse_N, weight_N, 0.02 * weight_N);
}

TEST(World, CompliantSpinIsTheSameInEitherRowOrder) {
  // The rigid support's solution is the row order's (SolverRowOrderReachesTheSolver: 0.02 rad
  // apart); compliant contacts have one solution, whichever order the solver visits them in.
  // Mean of 8 starts (one start's yaw scatters by 0.003 rad).
  auto mean_spin_yaw = [](SolverRowOrder order) {
    PhysicsConfig config = compliant_config();
    config.solver_row_order = order;
    double sum = 0.0;
    for (int k = 0; k < 8; ++k) {
      World world(crawler(), testing::flat(), config, start_pose(0.001 * k, 0.0, 0.01 * k));
      world.set_velocity_command(0.0, 0.5);
      world.advance(3.0);
      sum += std::remainder(testing::yaw_of(world.X_WR()) - 0.01 * k, 2 * M_PI);
    }
    return sum / 8;
  };
  const double normals_first = mean_spin_yaw(SolverRowOrder::kNormalsFirst);
  const double interleaved = mean_spin_yaw(SolverRowOrder::kInterleaved);
  std::printf("compliant spin yaw after 3 s: normals first %.4f, interleaved %.4f rad\n",
              normals_first, interleaved);
  EXPECT_NEAR(interleaved, normals_first, 0.005);
  EXPECT_NEAR(normals_first, 0.52, 0.05);
}

TEST(World, CompliantBeltsCreepOnASlopeAtTheirSlipDamping) {
  // Held belts on a 20 deg ramp: the slope's pull is carried by the belt points' slip damping,
  // so the robot creeps down at m g sin(20 deg) / (points x damping).
  const PhysicsConfig config = compliant_config();
  const double slope = core::deg_to_rad(20);
  const terrain::TerrainMesh ramp = testing::ramp(slope, -2.0, 2.0);
  // On the ramp at x = 0.5 m, R's origin kRestHeight off the surface along its normal.
  const core::Vec3 surface(0.5, 0.0, 2.5 * std::tan(slope));
  const core::Vec3 normal(-std::sin(slope), 0.0, std::cos(slope));
  World world(crawler(), ramp, config,
              core::make_pose(surface + testing::kRestHeight * normal, 0.0, -slope, 0.0));
  world.advance(1.0);
  const core::Vec3 p0 = world.X_WR().translation();
  world.advance(2.0);
  const core::Vec3 step = world.X_WR().translation() - p0;
  const double speed = step.norm() / 2.0;
  int belt_points = 0;
  for (const Contact& c : world.contacts()) {
    belt_points += c.part == core::RobotPart::kMainBelt || c.part == core::RobotPart::kFlipperBelt;
  }
  const double expected = world.robot_mass_kg() * config.gravity_mps2 * std::sin(slope) /
                          (belt_points * config.belt_slip_damping_N_s_per_m);
  std::printf("creep on 20 deg: %.3f mm/s on %d belt points, expected %.3f mm/s\n", 1e3 * speed,
              belt_points, 1e3 * expected);
  EXPECT_LT(step.x(), 0.0) << "down the slope";
  EXPECT_NEAR(speed, expected, 0.1 * expected);
}

TEST(World, CompliantRobotAtRestIsStill) {
  // Bullet's own friction mixing over-relaxes a row by 1 + c x m_row (sim/friction_solver.hpp):
  // with it the crawler at rest on flat ground jittered at 0.6 mm/s rms.
  World world(crawler(), testing::flat(), compliant_config(), start_pose());
  world.advance(1.0);
  double sum2 = 0.0;
  const int steps = 500;
  for (int k = 0; k < steps; ++k) {
    world.step();
    sum2 += world.twist().v_W.squaredNorm();
  }
  const double rms = std::sqrt(sum2 / steps);
  std::printf("speed at rest: %.4f mm/s rms\n", 1e3 * rms);
  EXPECT_LT(rms, 5e-5);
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

namespace crawlbench::sim {
namespace {

using testing::crawler;
using testing::start_pose;

TEST(World, SpinInPlace) {
  PhysicsConfig config;
  World world(crawler(), testing::flat(), config, start_pose());
  world.advance(0.5);
  world.set_velocity_command(0.0, 0.5);
  world.advance(2.0);
  const double yaw0 = testing::yaw_of(world.X_WR());
  const core::Vec3 p0 = world.X_WR().translation();
  world.advance(2.0);
  double dyaw = core::wrap_angle(testing::yaw_of(world.X_WR()) - yaw0);
  const double rate = dyaw / 2.0;
  const double drift = (world.X_WR().translation() - p0).head<2>().norm();
  std::printf("spin: yaw rate %.4f rad/s for 0.5 commanded (slip ratio %.3f), drift %.4f m/2s\n",
              rate, 1.0 - rate / 0.5, drift);
  EXPECT_GT(rate, 0.0);   // counter-clockwise, as commanded
  EXPECT_LT(rate, 0.5);   // skid steering slips
  EXPECT_GT(rate, 0.05);  // but it does turn with flippers on the ground
  EXPECT_LT(drift, 0.05);
  // Negative command turns the other way.
  world.set_velocity_command(0.0, -0.5);
  world.advance(1.0);
  EXPECT_LT(world.twist().w_W.z(), 0.0);
}

TEST(World, ArcCurvatureSign) {
  PhysicsConfig config;
  for (double omega : {0.3, -0.3}) {
    World world(crawler(), testing::flat(), config, start_pose(-1.0));
    world.advance(0.3);
    world.set_velocity_command(0.2, omega);
    world.advance(4.0);
    const core::Pose X = world.X_WR();
    std::printf("arc omega %.2f: x %.3f y %.3f yaw %.3f rad\n", omega, X.translation().x(),
                X.translation().y(), testing::yaw_of(X));
    EXPECT_GT(testing::yaw_of(X) * omega, 0.0);
    EXPECT_GT(X.translation().y() * omega, 0.0);  // left turn for omega > 0
    EXPECT_GT(X.translation().x(), -1.0 + 0.3);
  }
}

TEST(World, FlipperAnglesRaiseTipsAndReadBack) {
  PhysicsConfig config;
  const auto& model = crawler();
  World world(model, testing::flat(), config, start_pose());
  world.advance(0.3);
  world.set_flipper_targets({0.4, 0.2, 0.3, 0.1});
  world.advance(1.5);
  const auto states = world.flipper_states();
  const auto X = world.link_poses_W();
  const double want[4] = {0.4, 0.2, 0.3, 0.1};
  for (int f = 0; f < 4; ++f) {
    EXPECT_NEAR(states[f].angle_rad, want[f], 0.01) << f;
    const int link = model.joints[model.flipper_joints[f]].child_link;
    const core::Vec3 tip = X[link] * core::Vec3(0.29, 0, 0);
    const core::Vec3 joint = X[link].translation();
    EXPECT_NEAR(std::asin((tip.z() - joint.z()) / 0.29), want[f], 0.02) << f;
  }
  // The LiDAR link sits on top of the body.
  const core::Vec3 lidar = X[model.lidar_link].translation() - world.X_WR().translation();
  EXPECT_NEAR(lidar.z(), 0.15, 1e-3);
  // Targets beyond the joint limit are clamped to +-70 deg, also when pushing a rear tip down
  // into the ground lifts that corner of the robot, and the motor pushes within its 100 N m
  // effort limit. Lifting the corner takes a push of more than 10 N m; once the robot has
  // rolled on to its right side (stable on the right belts and LB's tip) LB's torque also
  // carries the friction at its tip, so it is checked while it lifts.
  world.set_flipper_targets({2.0, -2.0, 0.0, 0.0});
  double hardest_push_Nm = 0.0, largest_torque_Nm = 0.0;
  for (int i = 0; i < 2000; ++i) {
    world.step();
    const double tau = world.flipper_states()[1].torque_Nm;
    hardest_push_Nm = std::min(hardest_push_Nm, tau);
    largest_torque_Nm = std::max(largest_torque_Nm, std::abs(tau));
  }
  const auto held = world.flipper_states();
  const int lb_link = model.joints[model.flipper_joints[1]].child_link;
  const double lb_joint_rise = world.link_poses_W()[lb_link].translation().z() - 0.082;
  std::printf(
      "LF at +limit %.4f rad; LB pushing down %.4f rad, hardest push %.1f N m, LB joint "
      "%.3f m above the ground\n",
      held[0].angle_rad, held[1].angle_rad, hardest_push_Nm, lb_joint_rise);
  EXPECT_NEAR(held[0].angle_rad, core::deg_to_rad(70), 0.02);
  EXPECT_NEAR(held[1].angle_rad, core::deg_to_rad(-70), 0.02);
  EXPECT_GT(lb_joint_rise, 0.15);  // the corner is lifted
  EXPECT_LT(hardest_push_Nm, -10.0);
  EXPECT_LT(largest_torque_Nm, 100.0 + 1.0);
}

TEST(World, FlipperStepResponse) {
  PhysicsConfig config;
  World world(crawler(), testing::flat(), config, start_pose());
  world.set_flipper_targets({0.0, 0.0, 0.0, 0.0});
  world.advance(0.5);
  world.set_flipper_targets({0.5, 0.0, 0.0, 0.0});
  double peak = 0;
  double settle = -1;
  double max_rate = 0;
  const double t0 = world.time_s();
  std::vector<std::pair<double, double>> trace;
  while (world.time_s() - t0 < 2.0) {
    world.step();
    const double q = world.flipper_states()[0].angle_rad;
    peak = std::max(peak, q);
    max_rate = std::max(max_rate, std::abs(world.flipper_states()[0].velocity_radps));
    if (std::abs(q - 0.5) > 0.02 * 0.5)
      settle = -1;
    else if (settle < 0)
      settle = world.time_s() - t0;
    trace.emplace_back(world.time_s() - t0, q);
  }
  const double overshoot = (peak - 0.5) / 0.5;
  std::printf(
      "flipper 0.5 rad step: overshoot %.2f %%, settles (2%%) in %.3f s, final %.4f, "
      "torque %.2f N m\n",
      100 * overshoot, settle, world.flipper_states()[0].angle_rad,
      world.flipper_states()[0].torque_Nm);
  EXPECT_LT(overshoot, 0.10);
  // The URDF velocity limit (1.5 rad/s) holds; the motion is velocity-limited, not slow.
  EXPECT_LT(max_rate, 1.5 * 1.02);
  EXPECT_GT(max_rate, 1.5 * 0.9);
  EXPECT_GT(settle, 0.0);
  EXPECT_LT(settle, 0.8);
  // Holding against gravity: the flipper's weight at ~0.145 m cos(0.5) needs ~3.7 N m.
  EXPECT_NEAR(world.flipper_states()[0].torque_Nm, 3.0 * 9.81 * 0.145 * std::cos(0.5), 0.8);
}

TEST(World, RearFlippersLiftTheBody) {
  PhysicsConfig config;
  const auto& model = crawler();
  World world(model, testing::flat(), config, start_pose());
  world.advance(0.3);
  world.set_flipper_targets({0.0, -0.6, 0.0, -0.6});
  world.advance(2.0);
  const auto X = world.X_WR();
  const auto s = world.flipper_states();
  // The rear pulley axis rises by about l_f sin(0.6) while the front stays down: nose down.
  const core::Vec3 rear_axis = X * core::Vec3(-0.225, 0, 0);
  std::printf(
      "rear lift: rear axis z %.4f (flat %.3f), pitch %.4f, LB torque %.2f N m, "
      "LB angle %.4f\n",
      rear_axis.z(), testing::kRestHeight, testing::pitch_of(X), s[1].torque_Nm, s[1].angle_rad);
  // Geometry: the rear flipper tips on the ground, at -0.6 to the body pitched by p.
  const double pitch = testing::pitch_of(X);
  EXPECT_NEAR(rear_axis.z() - testing::kRestHeight, 0.29 * std::sin(0.6 - pitch), 0.01);
  EXPECT_GT(testing::pitch_of(X), 0.1);
  EXPECT_NEAR(s[1].angle_rad, -0.6, 0.03);
  EXPECT_LT(s[1].torque_Nm, -5.0);  // pushing the tip down holds weight
  // All four down: the body hangs on its flippers, main belts off the ground.
  world.set_flipper_targets({-0.5, -0.5, -0.5, -0.5});
  world.advance(2.0);
  int main_belt = 0;
  for (const auto& c : world.contacts()) main_belt += c.part == RobotPart::kMainBelt;
  const double z = world.X_WR().translation().z();
  std::printf("all four at -0.5: body z %.4f, main-belt contacts %d\n", z, main_belt);
  EXPECT_EQ(main_belt, 0);
  EXPECT_NEAR(z, testing::kRestHeight + 0.29 * std::sin(0.5), 0.01);
}

TEST(World, ContactsAreClassifiedByPart) {
  PhysicsConfig config;
  const auto& model = crawler();
  {
    World world(model, testing::flat(), config, start_pose());
    world.advance(0.5);
    int main = 0, flip = 0, other = 0;
    double impulse = 0;
    for (const auto& c : world.contacts()) {
      const core::Vec3 p_R = world.X_WR().inverse() * c.p_W;
      if (c.part == RobotPart::kMainBelt) {
        ++main;
        EXPECT_GE(std::abs(p_R.y()), 0.12 - 0.003);
        EXPECT_LE(std::abs(p_R.y()), 0.22 + 0.003);
        EXPECT_EQ(c.flipper, -1);
      } else if (c.part == RobotPart::kFlipperBelt) {
        ++flip;
        EXPECT_GE(std::abs(p_R.y()), 0.23 - 0.003);
        EXPECT_LE(std::abs(p_R.y()), 0.29 + 0.003);
        EXPECT_GE(c.flipper, 0);
      } else {
        ++other;
      }
      EXPECT_GT(c.n_W.z(), 0.99);
      impulse += c.normal_impulse_Ns;
    }
    EXPECT_GT(main, 0);
    EXPECT_GT(flip, 0);
    EXPECT_EQ(other, 0);
    // The normal impulses carry the weight.
    EXPECT_NEAR(impulse / world.dt_s(), world.robot_mass_kg() * 9.81, 0.05 * 47 * 9.81);
  }
  {
    // Upside down: the LiDAR touches first.
    World world(model, testing::flat(), config, core::make_pose(core::Vec3(0, 0, 0.3), M_PI, 0, 0),
                {-0.5, -0.5, -0.5, -0.5});
    bool sensor = false;
    for (int i = 0; i < 300 && !sensor; ++i) {
      world.step();
      for (const auto& c : world.contacts()) sensor |= c.part == RobotPart::kSensor;
    }
    EXPECT_TRUE(sensor);
  }
  {
    // On its left side: flipper side plates are outermost.
    World world(model, testing::flat(), config,
                core::make_pose(core::Vec3(0, 0, 0.32), -M_PI / 2, 0, 0));
    world.advance(0.5);
    int side = 0;
    for (const auto& c : world.contacts()) side += c.part == RobotPart::kFlipperSide;
    EXPECT_GT(side, 0);
  }
}

TEST(World, DivergenceIsReportedNotCrashed) {
  PhysicsConfig config;
  {
    World world(crawler(), testing::flat(), config, start_pose(0, 0, 0, -2.0));
    EXPECT_THROW(world.step(), DivergenceError);
    EXPECT_TRUE(world.diverged());
    EXPECT_NE(world.divergence_reason().find("below the terrain"), std::string::npos);
    EXPECT_THROW(world.step(), DivergenceError);
  }
  {
    PhysicsConfig tight = config;
    tight.max_linear_speed_mps = 0.5;
    World world(crawler(), testing::flat(), tight, start_pose(0, 0, 0, 0.5));
    EXPECT_THROW(world.advance(1.0), DivergenceError);
    EXPECT_NE(world.divergence_reason().find("runaway"), std::string::npos);
  }
  {
    core::Pose bad = start_pose();
    bad.translation().x() = std::nan("");
    World world(crawler(), testing::flat(), config, bad);
    EXPECT_THROW(world.advance(0.1), DivergenceError);
    EXPECT_NE(world.divergence_reason().find("non-finite"), std::string::npos);
  }
}

TEST(World, AdvanceRefusesDurationsItCannotRun) {
  PhysicsConfig config;
  World world(crawler(), testing::flat(), config, start_pose());
  world.advance(0.0);
  EXPECT_EQ(world.step_count(), 0);
  world.advance(0.6 * config.dt_s);  // rounds to one step
  EXPECT_EQ(world.step_count(), 1);
  EXPECT_THROW(world.advance(0.4 * config.dt_s), std::invalid_argument);
  EXPECT_THROW(world.advance(-1.0), std::invalid_argument);
  EXPECT_THROW(world.advance(std::nan("")), std::invalid_argument);
  EXPECT_EQ(world.step_count(), 1);
}

TEST(World, RefusesAJointPdRateThatIsNotAWholeNumberOfSteps) {
  PhysicsConfig config;
  config.dt_s = 1.0 / 1000;
  robot::RobotModel model = crawler();
  model.config.joint_pd.rate_hz = 300;  // would sample every 3 steps, at 333 Hz
  try {
    World world(model, testing::flat(), config, start_pose());
    ADD_FAILURE() << "a 300 Hz PD on 1 ms steps was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("would run at 333.333 Hz; nearest: 333.333 or 250 Hz"),
              std::string::npos)
        << e.what();
  }
  model.config.joint_pd.rate_hz = 250;
  EXPECT_NO_THROW(World(model, testing::flat(), config, start_pose()));
}

TEST(World, IsMovable) {
  PhysicsConfig config;
  World a(crawler(), testing::flat(), config, start_pose());
  a.set_velocity_command(0.2, 0.0);
  a.advance(0.5);
  World b = std::move(a);
  b.advance(1.0);
  EXPECT_GT(b.X_WR().translation().x(), 0.15);
}

TEST(World, PushesLoosePieces) {
  PhysicsConfig config;
  terrain::TerrainMesh terrain = testing::flat();
  terrain::LoosePiece box;
  const double h = 0.05;  // a 10 cm cube, 2 kg, 0.9 m ahead
  for (int i = 0; i < 8; ++i) {
    box.vertices_P.emplace_back((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h);
  }
  box.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                   {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  box.X_WP = core::make_pose(core::Vec3(0.9, 0.0, h + 0.001), 0, 0, 0);
  box.mass_kg = 2.0;
  terrain.loose_pieces.push_back(box);
  World world(crawler(), terrain, config, start_pose());
  world.advance(0.3);
  EXPECT_NEAR(world.loose_piece_poses_W()[0].translation().z(), h, 0.005);
  world.set_velocity_command(0.2, 0.0);
  bool touched = false;
  for (int i = 0; i < 5000; ++i) {
    world.step();
    for (const auto& c : world.contacts()) touched |= c.with_loose_piece;
  }
  EXPECT_TRUE(touched);
  // Pushed (or climbed over and left behind): it moved from where it was.
  EXPECT_GT((world.loose_piece_poses_W()[0].translation() - box.X_WP.translation()).norm(), 0.05);
}

TEST(World, LoosePiecesFallAtG) {
  // 144 loose cubes dropped from 1 m in a 12 x 12 grid, 2 cm apart: near enough that the
  // broadphase pairs neighbours, yet never touching, so each cube is its own simulation island,
  // and enough pairs that Bullet solves the islands in several batches. Every cube falls at g:
  // after 0.3 s it has dropped g t^2 / 2 (within the semi-implicit Euler step's g dt t / 2).
  // The first island manager let a pair's empty contact manifold pull a cube into its
  // neighbour's batch as well as its own, which applied gravity to it twice or more a step (a
  // pile of loose rubble gained 15 J in 0.2 s, medium rubble trial 98 of the study).
  PhysicsConfig config;
  terrain::TerrainMesh terrain = testing::flat();
  const double h = 0.05, pitch = 2 * h + 0.02;
  for (int i = 0; i < 144; ++i) {
    terrain::LoosePiece box;
    for (int k = 0; k < 8; ++k) {
      box.vertices_P.emplace_back((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h);
    }
    box.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                     {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    box.X_WP = core::make_pose(core::Vec3(2.0 + pitch * (i % 12), pitch * (i / 12), 1.0), 0, 0, 0);
    box.mass_kg = 2.0;
    terrain.loose_pieces.push_back(box);
  }
  World world(crawler(), terrain, config, start_pose());
  const double t = 0.3;
  world.advance(t);
  const double g = config.gravity_mps2;
  const std::vector<core::Pose> X_WP = world.loose_piece_poses_W();
  for (size_t i = 0; i < X_WP.size(); ++i) {
    EXPECT_NEAR(1.0 - X_WP[i].translation().z(), 0.5 * g * t * t, 0.5 * g * config.dt_s * t + 1e-9)
        << "cube " << i;
  }
  // Free fall: the audit sees no energy gain.
  EXPECT_LT(world.energy_audit().largest_injection_J(), 1e-3);
}

TEST(World, TerrainSeamsDoNotKickTheRobot) {
  // The ramp mesh has a seam between coplanar triangles at x = -0.32. Without the internal-edge
  // fix the tracks crossing it got normals tilted 68 deg backwards and the robot yawed 0.015 rad.
  PhysicsConfig config;
  World world(crawler(), testing::ramp(core::deg_to_rad(25), 0.6, 0.5), config, start_pose(-0.4));
  world.advance(0.5);
  world.set_velocity_command(0.2, 0.0);
  double min_nz = 1.0;
  for (int i = 0; i < 1000; ++i) {  // 1 s, all on the flat part
    world.step();
    for (const auto& c : world.contacts()) min_nz = std::min(min_nz, c.n_W.z());
  }
  EXPECT_GT(min_nz, 0.9999);
  EXPECT_LT(std::abs(testing::yaw_of(world.X_WR())), 1e-3);
  EXPECT_LT(std::abs(world.X_WR().translation().y()), 1e-3);
}

}  // namespace
}  // namespace crawlbench::sim
