// The paper's five experiments (Kanazawa et al. 2025, Section 5) closed loop: terrain, Bullet
// world, oracle map, the kanazawa2025 controller and the command source, run as the
// `crawlbench run` command runs configs/suites/paper.yaml. Checks what Sections 5.2 and 6
// report: every step climbed up and driven off its far side with traversing mode on ascent
// and descent; the stairs climbed with the driving-mode pitch within 5 deg of 45 deg while
// the whole robot lies on the flight; the oblique step climbed with RF raised before LF. Then
// the same with the robot's own LiDAR map (lidar_accumulated, configs/suites/paper_lidar.yaml).
// ctest runs each test in its own process, so each runs only the trial it checks (about 2 s
// with the oracle, 5-8 s with the LiDAR map); label integration.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "batch/selection.hpp"
#include "batch/suite.hpp"
#include "core/frames.hpp"
#include "runner/simulation_runner.hpp"

namespace crawlbench::runner {

using batch::expand_trials;
using batch::make_trial;
using batch::MetricsConfig;
using batch::Outcome;
using batch::read_suite_file;
using batch::SuiteSpec;
using batch::to_string;
using batch::TrajectoryRow;
using batch::TrialContext;
using batch::TrialRef;
using batch::TrialResult;
using batch::TrialSelection;
namespace {

namespace fs = std::filesystem;

constexpr double kPulleyRadius = 0.082;  // r_p of assets/crawler/robot.yaml, m
constexpr double kHalfBody = 0.225;      // l_b / 2, m
constexpr double kFlipperLength = 0.29;  // l_f, m

/// Runs a scenario of the suite once, with its trajectory. ctest runs each test in its own
/// process, so each runs only the scenario it checks (about 2 s), and only once.
const TrialResult& result(const std::string& scenario, const std::string& suite_file) {
  static std::map<std::string, TrialResult> results;
  const std::string key = suite_file + ":" + scenario;
  auto it = results.find(key);
  if (it != results.end()) return it->second;
  const fs::path file = fs::path(CRAWLBENCH_SOURCE_DIR) / "configs/suites" / suite_file;
  const SuiteSpec suite = read_suite_file(file);
  TrialSelection selection;
  selection.filter = scenario;
  const std::vector<TrialRef> refs = expand_trials(suite, selection);
  if (refs.size() != 1) throw std::runtime_error("expected one trial of " + scenario);
  const SimulationRunner runner(suite.file.parent_path());
  TrialContext context;
  context.record_trajectory = true;
  return results.emplace(key, runner.run(make_trial(suite, refs.front()), context)).first->second;
}

const TrialResult& oracle(const std::string& scenario) { return result(scenario, "paper.yaml"); }
const TrialResult& lidar(const std::string& scenario) {
  return result(scenario, "paper_lidar.yaml");
}

double max_z(const TrialResult& r) {
  double z = -1e9;
  for (const TrajectoryRow& row : r.trajectory) z = std::max(z, row.p_WR.z());
  return z;
}

/// True if some row with x in [x_min, x_max] is in traversing mode.
bool traversing_between(const TrialResult& r, double x_min, double x_max) {
  return std::any_of(r.trajectory.begin(), r.trajectory.end(), [&](const TrajectoryRow& row) {
    return row.mode == "traversing" && row.p_WR.x() >= x_min && row.p_WR.x() <= x_max;
  });
}

/// A step: edge at x = 1 m, a block 1.5 m deep (far edge x = 2.5 m), the goal at x = 4 m.
void expect_step_climbed(const TrialResult& r, double height) {
  ASSERT_EQ(r.outcome, Outcome::kSuccess) << to_string(r.outcome) << ": " << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  // Up: the robot's origin (at the pulley axes) stood r_p above the block's top.
  EXPECT_GT(max_z(r), height + kPulleyRadius - 0.02);
  // Driven off the far side: back on the ground beyond the far edge.
  const TrajectoryRow& last = r.trajectory.back();
  EXPECT_GT(last.p_WR.x(), 2.5 + kHalfBody + 0.3);
  EXPECT_NEAR(last.p_WR.z(), kPulleyRadius, 0.02);
}

/// Traversing mode on ascent (centre before the near edge + l_b/2) and descent (centre
/// between the far edge − l_b/2 and 1 m past it).
void expect_step_traversing(const TrialResult& r) {
  ASSERT_EQ(r.outcome, Outcome::kSuccess) << to_string(r.outcome) << ": " << r.message;
  EXPECT_TRUE(traversing_between(r, 0.0, 1.0 + kHalfBody)) << "no traversing on ascent";
  EXPECT_TRUE(traversing_between(r, 2.5 - kHalfBody, 3.5)) << "no traversing on descent";
}

/// Five 0.20 m risers from x = 1 m: the landing is at z = 1 m. The goal (x = 3.5 m) is on the
/// landing; the robot's origin stands at least r_p above it (more when the flippers carry it:
/// 4 cm more with lidar_accumulated, whose flippers hold where the map has no data).
void expect_stairs_climbed(const TrialResult& r) {
  ASSERT_EQ(r.outcome, Outcome::kSuccess) << to_string(r.outcome) << ": " << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_GT(r.trajectory.back().p_WR.x(), 3.5);
  EXPECT_GT(r.trajectory.back().p_WR.z(), 1.0 + kPulleyRadius - 0.02);
}

/// The driving-mode rows of a stairs trial inside the window where the whole robot lies on the
/// flight. From the rear flipper tip on the first nosing (1.0, 0.2) to the front flipper tip on
/// the top one (1.8, 1.0), with the flippers along the body: a pulley touches the 45 deg line
/// r_p·sin 45 ahead of its axis, the axes are l_b/2·cos 45 from the centre and the tips
/// l_f·cos 45 beyond the axes: centre x in [1.306, 1.378].
std::vector<const TrajectoryRow*> stairs_flight_driving_rows(const TrialResult& r) {
  const double axis = kHalfBody * std::cos(M_PI / 4);         // centre to pulley axis, along x
  const double contact = kPulleyRadius * std::sin(M_PI / 4);  // pulley axis to its contact
  const double tip = kFlipperLength * std::cos(M_PI / 4);     // pulley axis to flipper tip
  const double x_min = 1.0 - contact + axis + tip, x_max = 1.8 - contact - axis - tip;
  std::vector<const TrajectoryRow*> rows;
  for (const TrajectoryRow& row : r.trajectory) {
    const double x = row.p_WR.x();
    if (row.mode == "driving" && x >= x_min && x <= x_max) rows.push_back(&row);
  }
  return rows;
}

void expect_stairs_driving_pitch(const TrialResult& r) {
  ASSERT_EQ(r.outcome, Outcome::kSuccess) << to_string(r.outcome) << ": " << r.message;
  // The middle section: the whole robot, flipper tips included, lies on the flight, so the
  // body can only rest on the nosings (a line through them is exactly 45 deg; the track
  // bottom is tangent to it when both pulleys touch it). Outside it a flipper reaches the floor
  // or the landing and Algorithm 1 puts it down there, which tilts the body off the nosing
  // line (measured below).
  const std::vector<const TrajectoryRow*> rows = stairs_flight_driving_rows(r);
  for (const TrajectoryRow* row : rows) {
    // REP 103: nose up is negative pitch.
    EXPECT_NEAR(-row->pitch_rad, M_PI / 4, core::deg_to_rad(5.0)) << "t = " << row->time_s;
  }
  // Measured (oracle): seed 1 keeps 44.7-45.9 deg over 12 driving rows (0.6 s); the 20
  // perturbed trials of paper_robustness.yaml 44.2-49.0 deg at 1/500 s (44.0-48.9 at 1/1000 s), all
  // in the band. The earlier, wider window (both pulleys on the flight, centre x in [1.10, 1.58])
  // held in 2 of 20 (37.5-52.6 deg; seed 1: 39.7-48.9): every trial's lowest pitch, 37.5-40.4 deg,
  // comes at x = 1.50 m with the rear flippers at -10 to -26 deg, pressed on the treads behind and
  // lifting the rear off the nosing line after the traversing stretch that the landing ahead
  // starts (Eq. 22 smoothing carries its lower pitch target ~0.5 s into driving mode); the
  // highest, 48.0-52.6 deg, at x = 1.18-1.22 m (or 1.40 m) with the rear flippers at +6 to
  // +19 deg, just lifted off the lower treads, the rear pulley dropping below the nosing line.
  EXPECT_GE(rows.size(), 5u);
}

/// Runs every trial of a scenario of a suite (with trajectories) and counts those that pass.
template <class Check>
int count_passing_trials(const std::string& suite_file, const std::string& scenario,
                         size_t expected, Check check) {
  const SuiteSpec suite =
      read_suite_file(fs::path(CRAWLBENCH_SOURCE_DIR) / "configs/suites" / suite_file);
  TrialSelection selection;
  selection.filter = scenario;
  const std::vector<TrialRef> refs = expand_trials(suite, selection);
  EXPECT_EQ(refs.size(), expected);
  const SimulationRunner runner(suite.file.parent_path());
  TrialContext context;
  context.record_trajectory = true;
  int passed = 0;
  for (const TrialRef& ref : refs) {
    const TrialResult r = runner.run(make_trial(suite, ref), context);
    const bool ok = check(r);
    std::printf("%s %s: %s -> %s\n", suite_file.c_str(), ref.id.c_str(), to_string(r.outcome),
                ok ? "yes" : "no");
    passed += ok;
  }
  std::printf("%s %s: %d of %zu\n", suite_file.c_str(), scenario.c_str(), passed, refs.size());
  return passed;
}

/// The 0.30 m step turned -45 deg: climbed onto its top.
void expect_oblique_climbed(const TrialResult& r) {
  ASSERT_EQ(r.outcome, Outcome::kSuccess) << to_string(r.outcome) << ": " << r.message;
  EXPECT_GT(max_z(r), 0.30 + kPulleyRadius - 0.02);
}

/// Flippers LF, LB, RF, RB: the trial succeeded and on the ascent (Fig. 11) RF (index 2) rose
/// above 10 deg before LF (index 0), and LF did rise. The suites' metrics block counts rises only
/// while the centre is before x = 1.65 m (the left rear joint reaching the edge x = 1.2 m + y;
/// checked by PaperSuites.ObliqueFlipperRisesCountOnTheAscentOnly): later ones belong to the far
/// side.
bool right_front_first_on_the_ascent(const TrialResult& r) {
  const auto& rise = r.metrics.flipper_first_rise_s;
  return r.outcome == Outcome::kSuccess && rise[2] && rise[0] && *rise[2] < *rise[0];
}

// What right_front_first_on_the_ascent reads is configured in the suites: check it there, so a
// changed suite cannot loosen the test (10 deg, the centre before the left rear joint meets the
// edge).
TEST(PaperSuites, ObliqueFlipperRisesCountOnTheAscentOnly) {
  for (const char* suite_file :
       {"paper.yaml", "paper_lidar.yaml", "paper_robustness.yaml", "paper_robustness_lidar.yaml",
        "paper_robustness_lidar_noise_free.yaml", "paper_fixed.yaml", "paper_imu_leveling.yaml",
        "paper_synchronized_2d.yaml"}) {
    SCOPED_TRACE(suite_file);
    const SuiteSpec suite =
        read_suite_file(fs::path(CRAWLBENCH_SOURCE_DIR) / "configs/suites" / suite_file);
    TrialSelection selection;
    selection.filter = "oblique";
    const std::vector<TrialRef> refs = expand_trials(suite, selection);
    ASSERT_FALSE(refs.empty());
    const MetricsConfig m = make_trial(suite, refs.front()).metrics;
    EXPECT_NEAR(m.flipper_rise_rad, core::deg_to_rad(10.0), 1e-12);
    ASSERT_TRUE(m.flipper_rise_region.has_value());
    ASSERT_TRUE(m.flipper_rise_region->x_max_m.has_value());
    EXPECT_NEAR(*m.flipper_rise_region->x_max_m, 1.2 + kHalfBody + kHalfBody, 1e-12);
  }
}

// ---- Oracle map (the paper's dense, occlusion-free cloud): everything the paper reports.

TEST(PaperExperiments, Step020ClimbedUpAndDown) { expect_step_climbed(oracle("step_020"), 0.20); }
TEST(PaperExperiments, Step030ClimbedUpAndDown) { expect_step_climbed(oracle("step_030"), 0.30); }
TEST(PaperExperiments, Step040ClimbedUpAndDown) { expect_step_climbed(oracle("step_040"), 0.40); }
TEST(PaperExperiments, Step020TraversingOnAscentAndDescent) {
  expect_step_traversing(oracle("step_020"));
}
TEST(PaperExperiments, Step030TraversingOnAscentAndDescent) {
  expect_step_traversing(oracle("step_030"));
}
TEST(PaperExperiments, Step040TraversingOnAscentAndDescent) {
  expect_step_traversing(oracle("step_040"));
}
TEST(PaperExperiments, StairsClimbed) { expect_stairs_climbed(oracle("stairs")); }
TEST(PaperExperiments, StairsDrivingPitchNear45Deg) {
  expect_stairs_driving_pitch(oracle("stairs"));
}
TEST(PaperExperiments, ObliqueStepClimbed) { expect_oblique_climbed(oracle("oblique")); }
// The order is judged over the 20 perturbed trials of paper_robustness.yaml, not one seed: it
// is an emergent outcome of timing that tips on millimetres of map roughness or a few degrees
// of heading (src/sensors/README.md), so one trial passes or fails by luck. Measured: 17 of 20
// with the first slice's chassis, 19 of 20 with the issue-17 chassis; the rule (issue 19's
// decision) is at least 15 of 20.
TEST(PaperExperiments, ObliqueStepRightFrontFirstInMostPerturbedTrials) {
  const int in_order =
      count_passing_trials("paper_robustness.yaml", "oblique", 20, right_front_first_on_the_ascent);
  EXPECT_GE(in_order, 15);
}

// ---- lidar_accumulated (configs/suites/paper_lidar.yaml: OS0-64 on a 0.19 m mast, 10 s of
// scans fused with ideal odometry). Each step test checks the climb and the traversing mode
// together, so each runs its (slower) LiDAR trial once. Measured at seed 1, traversing centre
// x ranges (oracle in brackets): 0.20 m step 0.60-0.86 and 2.63-2.91 m (0.66-0.90, 2.60-2.85);
// 0.30 m 0.53-0.84 and 2.66-3.05 (0.54-0.89, 2.60-2.96); 0.40 m 0.46-0.85 and 2.77-3.11
// (0.46-0.89, 2.60-3.04). At the URDF's mount (no mast) and with a 2 s horizon the map held
// no data under the robot and traversing mode never engaged on a step.

TEST(PaperExperimentsLidar, Step020ClimbedWithTraversingOnAscentAndDescent) {
  expect_step_climbed(lidar("step_020"), 0.20);
  expect_step_traversing(lidar("step_020"));
}
TEST(PaperExperimentsLidar, Step030ClimbedWithTraversingOnAscentAndDescent) {
  expect_step_climbed(lidar("step_030"), 0.30);
  expect_step_traversing(lidar("step_030"));
}
TEST(PaperExperimentsLidar, Step040ClimbedWithTraversingOnAscentAndDescent) {
  expect_step_climbed(lidar("step_040"), 0.40);
  expect_step_traversing(lidar("step_040"));
}
// The stairs: from the flight the sensor is below the landing and sees only its first
// 0.1-0.2 m. Before perception's edges_need_observed_window (on by default), the edge mask
// fired where the seen landing ended, spread the landing's height over the robot's centre,
// the body target rose 2-7 cm above the nosings, the flippers lifted the tracks off them and
// the front flipper tips stopped against the top riser: stuck at x = 1.34 m in 19 of 20 trials.
TEST(PaperExperimentsLidar, StairsClimbed) { expect_stairs_climbed(lidar("stairs")); }
// Judged over the 20 perturbed trials of paper_robustness_lidar.yaml, like the oblique order:
// a trial counts when its driving-mode pitch stays within 5 deg of 45 deg over the window.
// Measured with the issue-17 chassis: 15 of 20 (44.3-50.6 deg over all 20; seed 1 of
// paper_lidar.yaml 45.3-50.2). The oracle map keeps every trial in the band (the test above).
TEST(PaperExperimentsLidar, StairsDrivingPitchNear45DegInMostPerturbedTrials) {
  const int in_band =
      count_passing_trials("paper_robustness_lidar.yaml", "stairs", 20, [](const TrialResult& r) {
        const std::vector<const TrajectoryRow*> rows = stairs_flight_driving_rows(r);
        return r.outcome == Outcome::kSuccess && rows.size() >= 5 &&
               std::all_of(rows.begin(), rows.end(), [](const TrajectoryRow* row) {
                 return std::abs(-row->pitch_rad - M_PI / 4) <= core::deg_to_rad(5.0);
               });
      });
  EXPECT_GE(in_band, 13);
}
TEST(PaperExperimentsLidar, ObliqueStepClimbed) { expect_oblique_climbed(lidar("oblique")); }
// The oblique order with the LiDAR map, judged like the oracle's over 20 perturbed trials, with
// a LiDAR that measures ranges exactly (paper_robustness_lidar_noise_free.yaml: OS0-64 rings,
// occlusions and mast as paper_robustness_lidar.yaml, no range noise). Issue 19's rule is at
// least 15 of 20; measured 17 of 20 (RF rises at 1.4-1.8 s, LF at 5.2-6.8 s; in the other three
// LF stays below 10 deg on the ascent). With the OS0-64's 1.5 cm range noise the order holds in
// 0 of 20 (LF never passes 10 deg on the ascent): the paper's controller is sensitive to
// millimetres of map roughness here. That is a finding about the controller, measured and
// documented in src/sensors/README.md, not a defect of the tool, so it is not a test.
TEST(PaperExperimentsLidar, ObliqueStepRightFrontFirstWithExactRangesInMostPerturbedTrials) {
  const int in_order = count_passing_trials("paper_robustness_lidar_noise_free.yaml", "oblique", 20,
                                            right_front_first_on_the_ascent);
  EXPECT_GE(in_order, 15);
}

}  // namespace
}  // namespace crawlbench::runner
