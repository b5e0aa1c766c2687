// Slow studies (ctest -L slow): the physics rate convergence study (dt vs dt/2) that chose
// PhysicsConfig::dt_s, and the robustness of the step verdicts (lowest height at which flat
// flippers fail, at dt and dt/2 and under small friction and mass changes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "climb_script.hpp"

namespace crawlbench::sim {
namespace {

using testing::crawler;

constexpr int kSpinStarts = 32;  // the mean's standard error is then about 0.003 rad

/// The quantities the metrics use, from a set of manoeuvres at one dt.
struct Metrics {
  core::Vec3 flat_p;  // pose after 5 s at 0.2 m/s
  double flat_yaw = 0;
  double spin_yaw = 0;     // mean yaw after 3 s at omega 0.5, over kSpinStarts starts
  double spin_yaw_sd = 0;  // its spread from one start to the next
  core::Vec3 ramp_p;       // after 10 s toward a 25 deg ramp
  double ramp_pitch = 0;
  double step_time = 0;  // when the scripted 0.20 m climb completes
  double step_max_pitch = 0;
  double mean_normal_force = 0;  // over the flat drive, N (should be the weight)
  double flat_contacts = 0;      // mean contact points per step on the flat
  double chassis_contact_s = 0;  // seconds with a chassis contact during the step climb
};

Metrics measure(double dt) {
  PhysicsConfig config;
  config.dt_s = dt;
  Metrics m;
  {
    World w(crawler(), testing::flat(), config, testing::start_pose(-2));
    w.set_velocity_command(0.2, 0.0);
    double force = 0;
    double count = 0;
    int64_t n = 0;
    while (w.time_s() < 5.0 - 1e-9) {
      w.step();
      if (w.time_s() < 1.0) continue;
      for (const auto& c : w.contacts()) force += c.normal_impulse_Ns / dt;
      count += static_cast<double>(w.contacts().size());
      ++n;
    }
    m.flat_p = w.X_WR().translation();
    m.flat_yaw = testing::yaw_of(w.X_WR());
    m.mean_normal_force = force / static_cast<double>(n);
    m.flat_contacts = count / static_cast<double>(n);
  }
  {
    // One spin's yaw moves by up to 0.02 rad when its start moves by 1 mm and 0.01 rad (which
    // of each piece's contact points the manifolds keep changes the skid friction's lever
    // arms): a single spin cannot tell dt apart from chance. Compare the mean over perturbed
    // starts instead.
    std::vector<double> yaws;
    for (int k = 0; k < kSpinStarts; ++k) {
      World w(crawler(), testing::flat(), config, testing::start_pose(0.001 * k, 0, 0.01 * k));
      w.set_velocity_command(0.0, 0.5);
      w.advance(3.0);
      yaws.push_back(testing::yaw_of(w.X_WR()) - 0.01 * k);
    }
    double sum = 0, sum2 = 0;
    for (double y : yaws) sum += y;
    m.spin_yaw = sum / kSpinStarts;
    for (double y : yaws) sum2 += (y - m.spin_yaw) * (y - m.spin_yaw);
    m.spin_yaw_sd = std::sqrt(sum2 / (kSpinStarts - 1));
  }
  {
    World w(crawler(), testing::ramp(core::deg_to_rad(25), 0.6, 0.5), config,
            testing::start_pose(-0.4));
    w.set_velocity_command(0.2, 0.0);
    w.advance(10.0);
    m.ramp_p = w.X_WR().translation();
    m.ramp_pitch = testing::pitch_of(w.X_WR());
  }
  {
    auto r = testing::climb_step(0.20, testing::Script::kFrontRaisedThenLowered, config);
    m.step_time = r.climbed ? r.time_s : -1;
    m.step_max_pitch = r.max_pitch;
  }
  {
    // Chassis contact time while climbing a 0.30 m step with the script (it scrapes).
    World w(crawler(), testing::step(0.30, 0.9), config, testing::start_pose(-0.3));
    w.set_velocity_command(0.2, 0.0);
    w.set_flipper_targets({0.5, 0, 0.5, 0});
    while (w.time_s() < 8.0) {
      w.step();
      bool chassis = false;
      for (const auto& c : w.contacts()) chassis |= c.part == RobotPart::kHull;
      if (chassis) m.chassis_contact_s += dt;
    }
  }
  return m;
}

TEST(ConvergenceStudy, DtVersusHalfDt) {
  std::printf("%-8s %-9s %-9s %-9s %-9s %-9s %-9s %-9s %-8s %-8s %-8s %-8s\n", "dt", "flat_x",
              "flat_y", "spin_yaw", "spin_sd", "ramp_x", "ramp_z", "ramp_pit", "step_t", "force_N",
              "contacts", "chassis_s");
  std::vector<std::pair<double, Metrics>> rows;
  // Every dt samples robot.yaml's 100 Hz flipper PD a whole number of steps (World refuses
  // a PD rate the physics rate does not divide): 1/200 s is the coarsest such rate near the
  // 1/240 s common in games.
  for (double dt : {1.0 / 200, 1.0 / 500, 1.0 / 1000, 1.0 / 2000}) {
    Metrics m = measure(dt);
    rows.emplace_back(dt, m);
    std::printf(
        "1/%-6.0f %-9.4f %-9.4f %-9.4f %-9.4f %-9.4f %-9.4f %-9.4f %-8.3f %-8.1f %-8.2f %-8.3f\n",
        1 / dt, m.flat_p.x(), m.flat_p.y(), m.spin_yaw, m.spin_yaw_sd, m.ramp_p.x(), m.ramp_p.z(),
        m.ramp_pitch, m.step_time, m.mean_normal_force, m.flat_contacts, m.chassis_contact_s);
  }
  // Tolerances for the default dt (1/1000) against 1/2000: position 1 cm, yaw and pitch
  // 0.01 rad (0.6 deg; for the spin, of the mean over its starts), climb time 0.1 s, mean
  // normal force 1 %, chassis contact time 0.1 s.
  const Metrics& a = rows[2].second;
  const Metrics& b = rows[3].second;
  EXPECT_LT((a.flat_p - b.flat_p).norm(), 0.01);
  EXPECT_LT(std::abs(a.spin_yaw - b.spin_yaw), 0.01);
  EXPECT_LT((a.ramp_p - b.ramp_p).norm(), 0.01);
  EXPECT_LT(std::abs(a.ramp_pitch - b.ramp_pitch), 0.01);
  EXPECT_GT(a.step_time, 0);
  EXPECT_GT(b.step_time, 0);
  EXPECT_LT(std::abs(a.step_time - b.step_time), 0.1);
  EXPECT_LT(std::abs(a.mean_normal_force - b.mean_normal_force), 0.01 * b.mean_normal_force);
  EXPECT_LT(std::abs(a.chassis_contact_s - b.chassis_contact_s), 0.1);
}

robot::RobotModel scaled_mass(double factor) {
  robot::RobotModel m = crawler();
  for (auto& link : m.links) {
    link.mass_kg *= factor;
    link.inertia_L *= factor;
  }
  return m;
}

TEST(ConvergenceStudy, StepVerdictsAreRobust) {
  struct Variant {
    const char* name;
    double dt;
    double mu;
    double mass;
  };
  const double dt = PhysicsConfig{}.dt_s;
  const Variant variants[] = {{"default", dt, 0.8, 1.0},   {"dt/2", dt / 2, 0.8, 1.0},
                              {"mu 0.72", dt, 0.72, 1.0},  {"mu 0.76", dt, 0.76, 1.0},
                              {"mass -10%", dt, 0.8, 0.9}, {"mass +10%", dt, 0.8, 1.1}};
  for (const auto& v : variants) {
    PhysicsConfig config;
    config.dt_s = v.dt;
    config.belt_friction = v.mu;
    const robot::RobotModel model = scaled_mass(v.mass);
    double lowest_fail = -1;
    for (double h = 0.06; h < 0.305 && lowest_fail < 0; h += 0.02) {
      auto r = testing::climb_step(h, testing::Script::kFlat, config, 12.0, 0.9, model);
      if (!r.climbed) lowest_fail = h;
    }
    const auto scripted = testing::climb_step(0.20, testing::Script::kFrontRaisedThenLowered,
                                              config, 20.0, 0.9, model);
    const auto flat30 = testing::climb_step(0.30, testing::Script::kFlat, config, 12.0, 0.9, model);
    const auto flat40 = testing::climb_step(0.40, testing::Script::kFlat, config, 12.0, 0.9, model);
    std::printf(
        "%-10s flat flippers: lowest failing step %.2f m; 0.30/0.40 m flat climbed %d/%d; "
        "0.20 m scripted climbed %d (t %.2f s)\n",
        v.name, lowest_fail, flat30.climbed, flat40.climbed, scripted.climbed, scripted.time_s);
    EXPECT_GT(lowest_fail, 0.0) << v.name;
    EXPECT_LE(lowest_fail, 0.30) << v.name;
    EXPECT_FALSE(flat30.climbed) << v.name;
    EXPECT_FALSE(flat40.climbed) << v.name;
    EXPECT_TRUE(scripted.climbed) << v.name;
  }
}

TEST(ConvergenceStudy, FrictionAtWhichFlatFlippersClimbA30cmStep) {
  // With flat flippers the front arc of the flipper belt climbs the vertical face by friction:
  // the wall pushes back with N = mu W_ground and the belt lifts with mu N. Whether that lifts
  // the front is a friction threshold, not a height one (any face taller than the tip arc
  // behaves alike). Bisect it for the 0.30 m step.
  double lo = 0.80;
  double hi = 0.88;
  PhysicsConfig config;
  config.belt_friction = lo;
  ASSERT_FALSE(testing::climb_step(0.30, testing::Script::kFlat, config, 12.0).climbed);
  config.belt_friction = hi;
  ASSERT_TRUE(testing::climb_step(0.30, testing::Script::kFlat, config, 12.0).climbed);
  for (int i = 0; i < 4; ++i) {
    config.belt_friction = (lo + hi) / 2;
    (testing::climb_step(0.30, testing::Script::kFlat, config, 12.0).climbed ? hi : lo) =
        config.belt_friction;
  }
  std::printf("flat flippers climb the 0.30 m step from belt mu in (%.3f, %.3f]\n", lo, hi);
  EXPECT_GT(lo, 0.8);
}

}  // namespace
}  // namespace crawlbench::sim
