// Slow studies (ctest -L slow): the convergence studies (dt vs dt/2, and solver iterations vs
// twice as many) that chose PhysicsConfig::dt_s and solver_iterations, and the robustness of the
// step verdicts (0.30 and 0.40 m never climbed with flat flippers, the scripted 0.20 m climb, at dt
// and dt/2 and under small friction and mass changes; the lowest step flat flippers fail is
// printed, not compared: it is chaotic, src/sim/README.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

#include "climb_script.hpp"

namespace crawlbench::sim {
namespace {

using testing::crawler;

// The spin's mean over this many perturbed starts has a standard error of about 0.002 rad.
// (At 32 starts, 0.004: the dt study passed its 0.01 rad tolerance by chance, 0.0094.)
constexpr int kSpinStarts = 128;

/// The quantities the metrics use, from a set of manoeuvres at one dt.
struct Metrics {
  core::Vec3 flat_p;  // pose after 5 s at 0.2 m/s
  double flat_yaw = 0;
  core::Vec3 ramp_p;  // after 10 s toward a 25 deg ramp
  double ramp_pitch = 0;
  double step_time = 0;  // when the scripted 0.20 m climb completes
  double step_max_pitch = 0;
  double mean_normal_force = 0;  // over the flat drive, N (should be the weight)
  double flat_contacts = 0;      // mean contact points per step on the flat
  double chassis_contact_s = 0;  // seconds with a chassis contact during the step climb
};

/// The yaw of a spin in place (3 s at omega 0.5 rad/s on flat ground): mean and spread over
/// kSpinStarts starts.
struct SpinYaw {
  double mean = 0;
  double sd = 0;
  double standard_error() const { return sd / std::sqrt(static_cast<double>(kSpinStarts)); }
};

SpinYaw spin_yaw(const PhysicsConfig& config) {
  // One spin's yaw moves by up to 0.02 rad when its start moves by 1 mm and 0.01 rad (which of
  // each piece's contact points the manifolds keep changes the skid friction's lever arms): a
  // single spin cannot tell dt apart from chance. Compare the mean over perturbed starts.
  std::vector<double> yaws;
  for (int k = 0; k < kSpinStarts; ++k) {
    World w(crawler(), testing::flat(), config,
            testing::start_pose(0.001 * (k % 32), 0.0005 * (k / 32), 0.01 * k));
    w.set_velocity_command(0.0, 0.5);
    w.advance(3.0);
    yaws.push_back(testing::yaw_of(w.X_WR()) - 0.01 * k);
  }
  SpinYaw r;
  for (double y : yaws) r.mean += y / kSpinStarts;
  double sum2 = 0;
  for (double y : yaws) sum2 += (y - r.mean) * (y - r.mean);
  r.sd = std::sqrt(sum2 / (kSpinStarts - 1));
  return r;
}

Metrics measure(const PhysicsConfig& config) {
  const double dt = config.dt_s;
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

// Every dt samples robot.yaml's 100 Hz flipper PD a whole number of steps (World refuses a PD
// rate the physics rate does not divide): 1/200 s is the coarsest such rate near the 1/240 s
// common in games (the default is 1/500 s: see src/sim/README.md for why not 1/200).
constexpr double kRates[] = {1.0 / 200, 1.0 / 400, 1.0 / 500, 1.0 / 1000, 1.0 / 2000, 1.0 / 4000};
/// The index of PhysicsConfig's default dt in kRates (the next one is half of it).
size_t default_rate_row() {
  for (size_t i = 0; i + 1 < std::size(kRates); ++i) {
    if (std::abs(kRates[i] - PhysicsConfig{}.dt_s) < 1e-12) return i;
  }
  ADD_FAILURE() << "the default dt and its half are not among the study's rates";
  return 0;
}

/// `measure` at each of kRates, printing each row with `print` as it comes.
template <class Measure, class Print>
auto across_rates(Measure measure, Print print) {
  std::vector<decltype(measure(PhysicsConfig{}))> rows;
  for (double dt : kRates) {
    PhysicsConfig config;
    config.dt_s = dt;
    rows.push_back(measure(config));
    char label[16];
    std::snprintf(label, sizeof label, "1/%.0f", 1 / dt);
    print(label, rows.back());
  }
  return rows;
}

/// The same at `base`'s dt (the default's unless given) for each solver iteration count.
template <class Measure, class Print>
auto across_iterations(std::initializer_list<int> counts, Measure measure, Print print,
                       const PhysicsConfig& base = {}) {
  std::vector<decltype(measure(PhysicsConfig{}))> rows;
  for (int iterations : counts) {
    PhysicsConfig config = base;
    config.solver_iterations = iterations;
    rows.push_back(measure(config));
    print(std::to_string(iterations).c_str(), rows.back());
  }
  return rows;
}

void print_header(const char* axis) {
  std::printf("%-8s %-9s %-9s %-9s %-9s %-9s %-8s %-8s %-8s %-8s\n", axis, "flat_x", "flat_y",
              "ramp_x", "ramp_z", "ramp_pit", "step_t", "force_N", "contacts", "chassis_s");
}

void print_row(const char* label, const Metrics& m) {
  std::printf("%-8s %-9.4f %-9.4f %-9.4f %-9.4f %-9.4f %-8.3f %-8.1f %-8.2f %-8.3f\n", label,
              m.flat_p.x(), m.flat_p.y(), m.ramp_p.x(), m.ramp_p.z(), m.ramp_pitch, m.step_time,
              m.mean_normal_force, m.flat_contacts, m.chassis_contact_s);
}

/// The study's tolerances between a setting and its refinement (half the dt, or twice the
/// solver iterations): position 1 cm, yaw and pitch 0.01 rad (0.6 deg), climb time 0.1 s, mean
/// normal force 1 %, chassis contact time 0.1 s.
void expect_converged(const Metrics& a, const Metrics& b) {
  EXPECT_LT((a.flat_p - b.flat_p).norm(), 0.01);
  EXPECT_LT((a.ramp_p - b.ramp_p).norm(), 0.01);
  EXPECT_LT(std::abs(a.ramp_pitch - b.ramp_pitch), 0.01);
  EXPECT_GT(a.step_time, 0);
  EXPECT_GT(b.step_time, 0);
  EXPECT_LT(std::abs(a.step_time - b.step_time), 0.1);
  EXPECT_LT(std::abs(a.mean_normal_force - b.mean_normal_force), 0.01 * b.mean_normal_force);
  EXPECT_LT(std::abs(a.chassis_contact_s - b.chassis_contact_s), 0.1);
}

TEST(ConvergenceStudy, DtVersusHalfDt) {
  print_header("dt");
  const std::vector<Metrics> rows = across_rates(measure, print_row);
  // The default dt against half of it.
  expect_converged(rows[default_rate_row()], rows[default_rate_row() + 1]);
}

TEST(ConvergenceStudy, SolverIterationsVersusTwice) {
  // The same manoeuvres at the default dt with fewer and more sequential-impulse iterations:
  // climb times and forces agree from 10 iterations, poses within 1 cm from 20 (ramp x 1.4220,
  // 1.4347, 1.4361, 1.4372, 1.4376, 1.4382 m at 10, 20, 25, 30, 50, 100). The skid turn has a
  // test of its own (SpinYawAcrossSolverIterations).
  print_header("iters");
  const int default_iterations = PhysicsConfig{}.solver_iterations;
  const std::vector<Metrics> rows = across_iterations(
      {10, 20, 30, default_iterations, 2 * default_iterations}, measure, print_row);
  // The default against twice as many.
  expect_converged(rows[3], rows[4]);
}

// The skid turn, on its own: its tolerance is also 0.01 rad, for the mean over kSpinStarts.
void print_spin(const char* label, const SpinYaw& s) {
  std::printf("%-8s spin yaw mean %.4f rad (standard error %.4f), sd over starts %.4f\n", label,
              s.mean, s.standard_error(), s.sd);
}

TEST(ConvergenceStudy, SpinYawAcrossRates) {
  // Compliant contacts, 128 starts (standard errors 0.0002): 0.5143, 0.5126, 0.5123, 0.5119,
  // 0.5121, 0.5125 rad at 1/200, 1/400, 1/500, 1/1000, 1/2000, 1/4000 s and 50 iterations. With
  // rigid contacts the turn converged with no rate (0.5208-0.5412, src/sim/README.md): its ~50
  // contacts are a statically indeterminate support, and how the weight was shared among them,
  // and so the skid torque, was the solver's choice.
  const std::vector<SpinYaw> rows = across_rates(spin_yaw, print_spin);
  // The default dt against half of it.
  EXPECT_LT(std::abs(rows[default_rate_row()].mean - rows[default_rate_row() + 1].mean), 0.01);
}

TEST(ConvergenceStudy, SpinYawAcrossSolverIterations) {
  // Compliant contacts at 1/500 s, 128 starts: 0.5110, 0.5123, 0.5124 rad at 25, 50, 100
  // iterations; 12 are too few (0.540). Rigid contacts did not converge (0.522, 0.539, 0.557 at
  // 25, 50, 100, 1/1000 s): this test failed with them.
  const int default_iterations = PhysicsConfig{}.solver_iterations;
  const std::vector<SpinYaw> rows = across_iterations(
      {default_iterations / 2, default_iterations, 2 * default_iterations}, spin_yaw, print_spin);
  // The default against twice as many.
  EXPECT_LT(std::abs(rows[1].mean - rows[2].mean), 0.01);
}

TEST(ConvergenceStudy, SpinYawAcrossSolverIterationsInterleaved) {
  // Each contact's friction rows solved right after its normal row: with compliant contacts
  // the order does not move the turn (0.5109, 0.5126, 0.5125 rad at 25, 50, 100 iterations,
  // against 0.5110, 0.5123, 0.5124 in the default order; 12 are too few in either, 0.540).
  // With rigid contacts it converged too, to a value of its own (0.543-0.548), and moved the
  // LiDAR stairs' verdicts (src/sim/README.md).
  PhysicsConfig interleaved;
  interleaved.solver_row_order = SolverRowOrder::kInterleaved;
  const int default_iterations = PhysicsConfig{}.solver_iterations;
  const std::vector<SpinYaw> rows =
      across_iterations({default_iterations / 2, default_iterations, 2 * default_iterations},
                        spin_yaw, print_spin, interleaved);
  EXPECT_LT(std::abs(rows[1].mean - rows[2].mean), 0.01);
  EXPECT_LT(std::abs(rows[0].mean - rows[1].mean), 0.01);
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
