#include "batch/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "analysis/aggregate.hpp"
#include "batch/scheduler.hpp"
#include "core/config_reader.hpp"
#include "core/frames.hpp"

namespace crawlbench::batch {

using analysis::summarize;
using core::Vec3;
namespace {

SuccessCriteria goal_at(double x_min, double time_limit = 60.0) {
  SuccessCriteria s;
  s.goal.x_min_m = x_min;
  s.time_limit_s = time_limit;
  s.stuck_window_s = 0.0;  // off unless a test turns it on
  return s;
}

StepSample at(double t, double x, double roll = 0, double pitch = 0) {
  StepSample s;
  s.time_s = t;
  s.X_WR = core::make_pose(Vec3(x, 0, 0.1), roll, pitch, 0);
  s.v_WR_W = Vec3(0.2, 0, 0);
  s.mode = "driving";
  return s;
}

/// Runs samples at fixed dt until the observer ends or t_max; `make` builds each sample.
MetricsObserver run(SuccessCriteria success, MetricsConfig config, double dt, double t_max,
                    const std::function<StepSample(double)>& make, bool record = false) {
  MetricsObserver o(std::move(success), config, record);
  const int n = static_cast<int>(std::lround(t_max / dt));
  for (int i = 0; i <= n && !o.done(); ++i) o.observe(make(i * dt));
  return o;
}

TEST(Metrics, DrivingIntoTheGoalIsASuccessWithTimeAndDistance) {
  const auto o = run(goal_at(1.0), {}, 0.01, 20.0, [](double t) { return at(t, 0.2 * t); });
  ASSERT_EQ(o.outcome(), Outcome::kSuccess);
  const TrialMetrics m = o.metrics();
  ASSERT_TRUE(m.time_to_goal_s.has_value());
  EXPECT_NEAR(*m.time_to_goal_s, 5.0, 1e-9);  // 1.0 m at 0.2 m/s, by hand
  EXPECT_NEAR(m.distance_made_good_m, 1.0, 1e-9);
  EXPECT_EQ(m.max_abs_pitch_rad, 0.0);
  EXPECT_EQ(m.mode_switches, 0);
  EXPECT_NEAR(m.time_in_mode_s.at("driving"), 5.0, 1e-9);
}

TEST(Metrics, MapReadsWithoutDataAreCountedAndShared) {
  MetricsObserver o(goal_at(1.0), {}, false);
  EXPECT_FALSE(o.metrics().map_missing_read_share.has_value());  // a controller we cannot see
  o.map_reads(3, 9);
  o.map_reads(0, 9);
  o.map_reads(9, 9);
  EXPECT_EQ(o.metrics().map_missing_reads, 12);
  ASSERT_TRUE(o.metrics().map_missing_read_share.has_value());
  EXPECT_NEAR(*o.metrics().map_missing_read_share, 12.0 / 27.0, 1e-15);
}

TEST(Metrics, TiltStatisticsByHand) {
  // Pitch 0.3 rad during [1, 3) s, 0 otherwise, roll -0.1 throughout; 4 s at dt = 0.01:
  // 401 samples, 200 of them at 0.3. max 0.3; p95 0.3 (more than 5 % of samples are 0.3);
  // RMS = sqrt(200 * 0.09 / 401); time above 10° = 2.0 s.
  MetricsConfig c;
  c.tilt_threshold_rad = core::deg_to_rad(10);
  const auto o = run(goal_at(100.0, 4.0), c, 0.01, 4.0, [](double t) {
    return at(t, 0.0 + 0.1 * t, -0.1, (t >= 1.0 - 1e-9 && t < 3.0 - 1e-9) ? 0.3 : 0.0);
  });
  EXPECT_EQ(o.outcome(), Outcome::kTimeout);
  const TrialMetrics m = o.metrics();
  EXPECT_EQ(m.steps, 401u);
  EXPECT_NEAR(m.max_abs_pitch_rad, 0.3, 1e-12);
  EXPECT_NEAR(m.p95_abs_pitch_rad, 0.3, 1e-12);
  EXPECT_NEAR(m.rms_pitch_rad, std::sqrt(200 * 0.09 / 401), 1e-12);
  EXPECT_NEAR(m.max_abs_roll_rad, 0.1, 1e-12);
  EXPECT_NEAR(m.rms_roll_rad, 0.1, 1e-12);
  EXPECT_NEAR(m.time_above_tilt_s, 2.0, 0.011);  // sampled at 10 ms
}

TEST(Metrics, TipOverStuckTimeoutAndOutOfBounds) {
  SuccessCriteria tip = goal_at(10.0);
  tip.tilt_limit_rad = core::deg_to_rad(80);
  const auto a = run(tip, {}, 0.01, 10.0, [](double t) { return at(t, 0.2 * t, 0.3 * t); });
  EXPECT_EQ(a.outcome(), Outcome::kTippedOver);
  EXPECT_NEAR(a.metrics().sim_time_s, core::deg_to_rad(80) / 0.3, 0.011);

  SuccessCriteria stuck = goal_at(10.0);
  stuck.stuck_window_s = 2.0;
  stuck.stuck_distance_m = 0.05;
  // Moves 0.2 m in the first second, then creeps at 1 cm/s: stuck 2 s after the creep began.
  const auto b = run(stuck, {}, 0.01, 20.0,
                     [](double t) { return at(t, t < 1.0 ? 0.2 * t : 0.2 + 0.01 * (t - 1.0)); });
  EXPECT_EQ(b.outcome(), Outcome::kStuck);
  // By hand: progress over [t - 2, t] is x(t) - x(t - 2) = 0.59 - 0.19 t for 2 <= t < 3,
  // below 0.05 m from t = 0.54 / 0.19 = 2.842 s; the first 10 ms sample after it is 2.85 s.
  EXPECT_NEAR(b.metrics().sim_time_s, 2.85, 1e-9);

  const auto c = run(goal_at(10.0, 3.0), {}, 0.01, 20.0, [](double t) { return at(t, 0.1 * t); });
  EXPECT_EQ(c.outcome(), Outcome::kTimeout);
  EXPECT_NEAR(c.metrics().sim_time_s, 3.0, 1e-9);
  EXPECT_FALSE(c.metrics().time_to_goal_s.has_value());

  SuccessCriteria bounded = goal_at(10.0);
  bounded.bounds = Region{};
  bounded.bounds->y_min_m = -1.0;
  bounded.bounds->y_max_m = 1.0;
  const auto d = run(bounded, {}, 0.01, 20.0, [](double t) {
    StepSample s = at(t, 0.1 * t);
    s.X_WR.translation().y() = 0.5 * t;
    return s;
  });
  EXPECT_EQ(d.outcome(), Outcome::kOutOfBounds);
  EXPECT_NEAR(d.metrics().sim_time_s, 2.0, 0.011);
}

// The runner's terrain footprint: leaving it ends the trial as out_of_bounds, not as the fall
// off the world's edge that would follow; starting outside it is a configuration error.
TEST(Metrics, TheTerrainsEdgeIsOutOfBoundsAndStartingBeyondItAnError) {
  MetricsConfig over_ground;
  over_ground.terrain_footprint = Region{};
  over_ground.terrain_footprint->x_min_m = -5.0;
  over_ground.terrain_footprint->y_max_m = 1.0;
  const auto sideways = run(goal_at(10.0), over_ground, 0.01, 20.0, [](double t) {
    StepSample s = at(t, 0.1 * t);
    s.X_WR.translation().y() = 0.5 * t;
    return s;
  });
  EXPECT_EQ(sideways.outcome(), Outcome::kOutOfBounds);
  EXPECT_NEAR(sideways.metrics().sim_time_s, 2.0, 0.011);
  EXPECT_NE(sideways.message().find("terrain's edge"), std::string::npos) << sideways.message();

  const auto beyond = run(goal_at(10.0), over_ground, 0.01, 20.0, [](double t) {
    StepSample s = at(t, 0.1 * t);
    s.X_WR.translation().y() = 1.5;
    return s;
  });
  EXPECT_EQ(beyond.outcome(), Outcome::kError);
  EXPECT_NEAR(beyond.metrics().sim_time_s, 0.0, 1e-9);

  const auto inside =
      run(goal_at(1.0), over_ground, 0.01, 20.0, [](double t) { return at(t, 0.1 * t); });
  EXPECT_EQ(inside.outcome(), Outcome::kSuccess);
}

TEST(Metrics, StuckWindowByHand) {
  // Standing still from the start: stuck exactly when a full window has passed.
  SuccessCriteria s = goal_at(10.0);
  s.stuck_window_s = 2.0;
  s.stuck_distance_m = 0.05;
  const auto o = run(s, {}, 0.01, 20.0, [](double t) { return at(t, 0.0); });
  EXPECT_EQ(o.outcome(), Outcome::kStuck);
  EXPECT_NEAR(o.metrics().sim_time_s, 2.0, 1e-9);
}

TEST(Metrics, StartingInsideTheGoalIsFlaggedAndNotASuccess) {
  const auto o = run(goal_at(-1.0), {}, 0.01, 1.0, [](double t) { return at(t, 0.0); });
  EXPECT_EQ(o.outcome(), Outcome::kError);
  ASSERT_EQ(o.flags().size(), 1u);
  EXPECT_EQ(o.flags()[0], "started_in_goal");
}

TEST(Metrics, NaNOrDivergenceIsAnError) {
  const auto a = run(goal_at(10.0), {}, 0.01, 5.0, [](double t) {
    StepSample s = at(t, 0.1 * t);
    if (t > 1.0) s.joint_angle_rad[2] = std::numeric_limits<double>::quiet_NaN();
    return s;
  });
  EXPECT_EQ(a.outcome(), Outcome::kError);
  EXPECT_NE(a.message().find("joint_angle_rad"), std::string::npos) << a.message();
  // Even a NaN pose that would read as "inside the goal" is no success.
  const auto b = run(goal_at(0.5), {}, 0.01, 5.0, [](double t) {
    StepSample s = at(t, 0.1 * t);
    if (t > 1.0) s.X_WR.translation().x() = std::numeric_limits<double>::quiet_NaN();
    return s;
  });
  EXPECT_EQ(b.outcome(), Outcome::kError);
  const auto c = run(goal_at(10.0), {}, 0.01, 5.0, [](double t) {
    StepSample s = at(t, 0.1 * t);
    if (t > 1.0) s.v_WR_W = Vec3(1e3, 0, 0);
    return s;
  });
  EXPECT_EQ(c.outcome(), Outcome::kError);
  EXPECT_NE(c.message().find("diverged"), std::string::npos);
}

TEST(Metrics, HullCollisionsMergeAcrossShortGapsAndKeepThePeak) {
  // Hull contact during [1.00, 1.50], [1.52, 1.60] (gap 20 ms < 0.1 s: same collision) and
  // [3.00, 3.10]: 2 collisions, 0.50 + 0.08 + 0.10 s, peak 4 N·s.
  auto in = [](double t, double a, double b) { return t >= a - 1e-9 && t <= b + 1e-9; };
  const auto o = run(goal_at(10.0, 5.0), {}, 0.01, 5.0, [&](double t) {
    StepSample s = at(t, 0.01 * t);
    if (in(t, 1.0, 1.5) || in(t, 1.52, 1.6) || in(t, 3.0, 3.1)) {
      s.contacts.push_back(
          {RobotPart::kHull, -1, Vec3(0.2, 0, 0), Vec3(-1, 0, 0), in(t, 3.05, 3.05) ? 4.0 : 1.0});
    }
    s.contacts.push_back({RobotPart::kMainBelt, -1, Vec3(0, 0, 0), Vec3(0, 0, 1), 9.0});
    return s;
  });
  const TrialMetrics m = o.metrics();
  EXPECT_EQ(m.hull_collisions, 2);
  EXPECT_NEAR(m.hull_collision_time_s, 0.50 + 0.08 + 0.10, 0.031);  // one dt per episode start
  EXPECT_EQ(m.hull_peak_impulse_Ns, 4.0);
}

TEST(Metrics, FlipperFrontalImpactsNeedABackwardNormalAndEnoughImpulse) {
  MetricsConfig c;
  c.impact_min_impulse_Ns = 0.5;
  const auto o = run(goal_at(10.0, 3.0), c, 0.01, 3.0, [](double t) {
    StepSample s = at(t, 0.2 * t);
    // A flipper tip against a riser ahead (normal -x while driving +x) at 1.0 s: an impact.
    if (std::fabs(t - 1.0) < 1e-9)
      s.contacts.push_back({RobotPart::kFlipperBelt, 0, Vec3(0.5, 0, 0), Vec3(-1, 0, 0.2), 2.0});
    // Riding on top of a step (normal +z): not an impact. Weak backward touch: not an impact.
    if (std::fabs(t - 2.0) < 1e-9) {
      s.contacts.push_back({RobotPart::kFlipperBelt, 0, Vec3(0.5, 0, 0), Vec3(0, 0, 1), 5.0});
      s.contacts.push_back({RobotPart::kFlipperSide, 2, Vec3(0.5, 0, 0), Vec3(-1, 0, 0), 0.1});
    }
    return s;
  });
  EXPECT_EQ(o.metrics().flipper_frontal_impacts, 1);
  EXPECT_EQ(o.metrics().flipper_peak_impact_Ns, 2.0);
}

TEST(Metrics, FlipperSideContactsPerFlipperMergeAcrossShortGaps) {
  // LF's side plate on a riser during [1.00, 1.30] and [1.35, 1.50] (gap 50 ms: one episode),
  // RF's during [3.00, 3.10]: 2 episodes, LF 0.30 + 0.15 s, RF 0.10 s. A side plate touching
  // without impulse, and a flipper belt on a riser, are no side contact.
  auto in = [](double t, double a, double b) { return t >= a - 1e-9 && t <= b + 1e-9; };
  const auto o = run(goal_at(10.0, 5.0), {}, 0.01, 5.0, [&](double t) {
    StepSample s = at(t, 0.01 * t);
    if (in(t, 1.0, 1.3) || in(t, 1.35, 1.5)) {
      s.contacts.push_back({RobotPart::kFlipperSide, 0, Vec3(0.5, 0.3, 0.2), Vec3(-1, 1, 0), 0.4});
    }
    if (in(t, 3.0, 3.1)) {
      s.contacts.push_back({RobotPart::kFlipperSide, 2, Vec3(0.5, -0.3, 0.2), Vec3(-1, 0, 0), 0.2});
    }
    if (in(t, 2.0, 2.5)) {
      s.contacts.push_back({RobotPart::kFlipperSide, 1, Vec3(-0.5, 0.3, 0), Vec3(0, 0, 1), 0.0});
      s.contacts.push_back({RobotPart::kFlipperBelt, 3, Vec3(0.5, -0.3, 0.1), Vec3(-1, 0, 0), 3.0});
    }
    return s;
  });
  const TrialMetrics m = o.metrics();
  EXPECT_EQ(m.flipper_side_contacts, 2);
  EXPECT_NEAR(m.flipper_side_contact_time_s[0], 0.30 + 0.15, 0.021);  // one dt per run start
  EXPECT_EQ(m.flipper_side_contact_time_s[1], 0.0);
  EXPECT_NEAR(m.flipper_side_contact_time_s[2], 0.10, 0.011);
  EXPECT_EQ(m.flipper_side_contact_time_s[3], 0.0);
}

TEST(Metrics, ChassisBelowTheAxlesCountsOnlyTheRootLinkUnderThePulleyAxes) {
  // The robot frame R at height 0.085 m (pulley axes): a chassis contact at z = 0.07 m is below
  // them during [1.0, 1.5]; one at z = 0.12 m (above the axes), one on another link's hull (a
  // track side face) at z = 0.03 m and a zero-impulse one below never count.
  auto in = [](double t, double a, double b) { return t >= a - 1e-9 && t <= b + 1e-9; };
  const auto o = run(goal_at(10.0, 3.0), {}, 0.01, 3.0, [&](double t) {
    StepSample s = at(t, 0.01 * t);
    s.X_WR.translation().z() = 0.085;
    if (in(t, 1.0, 1.5)) {
      s.contacts.push_back(
          {RobotPart::kHull, -1, Vec3(0.2, 0, 0.07), Vec3(-0.4, 0, 0.9), 0.3, true});
    }
    s.contacts.push_back({RobotPart::kHull, -1, Vec3(0.2, 0, 0.12), Vec3(-1, 0, 0), 0.3, true});
    s.contacts.push_back({RobotPart::kHull, -1, Vec3(0.0, 0.2, 0.03), Vec3(0, -1, 0), 0.3, false});
    s.contacts.push_back({RobotPart::kHull, -1, Vec3(0.1, 0, 0.07), Vec3(0, 0, 1), 0.0, true});
    return s;
  });
  EXPECT_NEAR(o.metrics().chassis_below_axle_time_s, 0.5, 0.011);
}

TEST(Metrics, FlipperFirstRiseCountsOnlyAboveTheAngleInsideTheRegion) {
  // x = 0.2 t; the region ends at x = 0.5 m (t = 2.5 s). LF reaches 0.3 rad (17 deg) at
  // 1.0 s: risen at 1.0. LB stays at 0.1 rad (5.7 deg < 10): never. RB reaches 0.2 rad at
  // 2.0 s: 2.0. RF reaches 0.3 rad only at 3.0 s, outside the region: never.
  MetricsConfig c;
  c.flipper_rise_region = Region{};
  c.flipper_rise_region->x_max_m = 0.5;
  const auto o = run(goal_at(10.0, 4.0), c, 0.01, 4.0, [](double t) {
    StepSample s = at(t, 0.2 * t);
    s.joint_angle_rad = {t >= 1.0 - 1e-9 ? 0.3 : 0.0, 0.1, t >= 3.0 - 1e-9 ? 0.3 : 0.0,
                         t >= 2.0 - 1e-9 ? 0.2 : 0.0};
    return s;
  });
  const auto& rise = o.metrics().flipper_first_rise_s;
  ASSERT_TRUE(rise[0].has_value());
  EXPECT_NEAR(*rise[0], 1.0, 1e-9);
  EXPECT_FALSE(rise[1].has_value());
  EXPECT_FALSE(rise[2].has_value());
  ASSERT_TRUE(rise[3].has_value());
  EXPECT_NEAR(*rise[3], 2.0, 1e-9);
}

std::string metrics_config_error(const std::string& text) {
  try {
    core::read_config_string(text, "m.yaml",
                             [](core::ConfigNode root) { return read_metrics_config(root); });
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Metrics, FlipperRiseConfigIsReadAndChecked) {
  const MetricsConfig c = core::read_config_string(
      "flipper_rise_deg: 20\nflipper_rise_region: {x_max_m: 1.65}\n", "m.yaml",
      [](core::ConfigNode root) { return read_metrics_config(root); });
  EXPECT_NEAR(c.flipper_rise_rad, core::deg_to_rad(20.0), 1e-12);
  ASSERT_TRUE(c.flipper_rise_region.has_value());
  EXPECT_EQ(c.flipper_rise_region->x_max_m, 1.65);
  const std::string angle = metrics_config_error("flipper_rise_deg: 95\n");
  EXPECT_NE(angle.find("m.yaml:1"), std::string::npos) << angle;
  EXPECT_NE(angle.find("flipper_rise_deg"), std::string::npos) << angle;
  const std::string region = metrics_config_error("flipper_rise_region: {}\n");
  EXPECT_NE(region.find("a region needs at least one of"), std::string::npos) << region;
}

TEST(Metrics, SummaryCountsFlipperSideContactsAndRisesPerTrial) {
  // Three trials with 0, 2 and 1 side-contact episodes: 1.0 per trial, 2 trials with one.
  // LF rose in the first and third, RF in the first only, LB and RB never.
  std::vector<nlohmann::json> records;
  const int episodes[] = {0, 2, 1};
  const nlohmann::json lf[] = {1.5, nullptr, 2.5}, rf[] = {1.0, nullptr, nullptr};
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json rise = {{"LF", lf[i]}, {"LB", nullptr}, {"RF", rf[i]}, {"RB", nullptr}};
    records.push_back(
        {{"scenario", "oblique"},
         {"outcome", "success"},
         {"metrics", {{"flipper_side_contacts", episodes[i]}, {"flipper_first_rise_s", rise}}}});
  }
  const nlohmann::json summary = summarize(records, {"oblique"}, StatisticsConfig{});
  const nlohmann::json& g = summary["scenarios"][0];
  EXPECT_DOUBLE_EQ(g["flipper_side_contacts_per_trial"].get<double>(), 1.0);
  EXPECT_EQ(g["trials_with_flipper_side_contact"].get<int>(), 2);
  const nlohmann::json& rises = g["trials_with_flipper_rise"];
  EXPECT_EQ(rises["LF"].get<int>(), 2);
  EXPECT_EQ(rises["LB"].get<int>(), 0);
  EXPECT_EQ(rises["RF"].get<int>(), 1);
  EXPECT_EQ(rises["RB"].get<int>(), 0);
}

TEST(Metrics, TheEndStateHoldsThePoseTheFlippersAndWhatTouchedInTheLastSecond) {
  // The hull touches until t = 1.5 s, the LB side plate until 2.6 s, the main belt throughout;
  // the robot tips over backwards (pitch -> -1.5 rad) at about 3 s.
  SuccessCriteria success = goal_at(100.0, 10.0);
  const auto o = run(success, {}, 0.01, 10.0, [](double t) {
    StepSample s = at(t, 1.0 + 0.01 * t, 0.0, -0.5 * t);
    s.mode = "traversing";
    s.joint_angle_rad = {0.1, 0.2, 0.3, 0.4};
    s.joint_target_rad = {0.1, 1.2, 0.3, 1.4};
    ContactSample belt{RobotPart::kMainBelt, -1, Vec3(1, 0, 0), Vec3(0, 0, 1), 1.0, true};
    s.contacts.push_back(belt);
    if (t < 1.5)
      s.contacts.push_back({RobotPart::kHull, -1, Vec3(1, 0, 0), Vec3(0, 0, 1), 1.0, true});
    if (t < 2.6) {
      s.contacts.push_back({RobotPart::kFlipperSide, 1, Vec3(1, 0, 0), Vec3(0, 0, 1), 1.0, false});
    }
    return s;
  });
  ASSERT_EQ(o.outcome(), Outcome::kTippedOver);
  const EndState& end = o.metrics().end;
  EXPECT_NEAR(end.time_s, 2.8, 0.011);  // tilt 0.5 t passes 80 deg = 1.396 rad at 2.79 s
  EXPECT_NEAR(end.p_WR.x(), 1.0 + 0.01 * end.time_s, 1e-9);
  EXPECT_NEAR(end.pitch_rad, -0.5 * end.time_s, 1e-9);
  EXPECT_EQ(end.mode, "traversing");
  EXPECT_EQ(end.joint_target_rad[3], 1.4);
  EXPECT_EQ(end.recent_contacts, (std::vector<std::string>{"main_belt", "flipper_side.LB"}));
}

TEST(Metrics, ModesTravelAndEnergyByHand) {
  // LF goes 0 -> 0.5 rad in 1 s and back in 1 s (travel 1.0 rad) with torque 2 N·m at
  // |0.5| rad/s: energy 2 * 0.5 * 2 s = 2 J. Mode traversing during [1, 2) s: 2 switches.
  const auto o = run(goal_at(10.0, 3.0), {}, 0.001, 3.0, [](double t) {
    StepSample s = at(t, 0.01 * t);
    const double up = std::min(t, 2.0);
    s.joint_angle_rad[0] = up <= 1.0 ? 0.5 * up : 0.5 * (2.0 - up);
    s.joint_velocity_radps[0] = t < 1.0 ? 0.5 : (t < 2.0 ? -0.5 : 0.0);
    s.joint_torque_Nm[0] = 2.0;
    s.mode = (t >= 1.0 - 1e-9 && t < 2.0 - 1e-9) ? "traversing" : "driving";
    return s;
  });
  const TrialMetrics m = o.metrics();
  EXPECT_NEAR(m.flipper_travel_rad[0], 1.0, 1e-9);
  EXPECT_EQ(m.flipper_travel_rad[1], 0.0);
  EXPECT_NEAR(m.joint_energy_J, 2.0, 0.002);
  EXPECT_EQ(m.mode_switches, 2);
  EXPECT_NEAR(m.time_in_mode_s.at("traversing"), 1.0, 0.0011);
  EXPECT_NEAR(m.time_in_mode_s.at("driving"), 2.0, 0.0011);
}

TEST(Metrics, TrajectoryIsRecordedAt20Hz) {
  const auto o = run(
      goal_at(10.0, 1.0), {}, 0.001, 1.0, [](double t) { return at(t, 0.1 * t); }, true);
  const auto& rows = o.trajectory();
  ASSERT_EQ(rows.size(), 21u);  // 0, 0.05, ..., 1.0
  EXPECT_NEAR(rows[1].time_s, 0.05, 1e-9);
  EXPECT_NEAR(rows.back().time_s, 1.0, 1e-9);
  EXPECT_NEAR(rows.back().p_WR.x(), 0.1, 1e-9);
}

TEST(Metrics, TrajectoryRowsListOnlyTheDebrisThatMoved) {
  // Two loose pieces: piece 0 stays, piece 1 slides 2 cm between 0.3 and 0.5 s, then turns.
  auto make = [](double t) {
    StepSample s = at(t, 0.1 * t);
    core::Pose X1 = core::make_pose(Vec3(2.0, 0, 0.05), 0, 0, 0);
    X1.translation().x() += 0.02 * std::clamp((t - 0.3) / 0.2, 0.0, 1.0);
    if (t > 0.72) X1 = core::make_pose(X1.translation(), 0, 0, 0.3);
    s.loose_piece_poses_W = {core::make_pose(Vec3(1.0, 0.5, 0.02), 0, 0, 0), X1};
    return s;
  };
  const auto o = run(goal_at(10.0, 1.0), {}, 0.001, 1.0, make, true);
  std::vector<std::pair<double, batch::DebrisPose>> moves;
  for (const auto& row : o.trajectory()) {
    for (const auto& d : row.moved_debris) moves.push_back({row.time_s, d});
  }
  // Rows every 0.05 s: the slide gives 0.35 .. 0.5 (5 mm per row), the turn 0.75.
  ASSERT_EQ(moves.size(), 5u);
  for (const auto& [t, d] : moves) EXPECT_EQ(d.piece, 1) << "piece 0 never moved";
  EXPECT_NEAR(moves.front().first, 0.35, 1e-9);
  EXPECT_NEAR(moves[3].second.X_WP.translation().x(), 2.02, 1e-9);
  EXPECT_NEAR(moves.back().first, 0.75, 1e-9);
  EXPECT_NEAR(core::rpy_from_rotation(moves.back().second.X_WP.linear()).yaw, 0.3, 1e-9);
  // A trajectory's JSON (--isolate, MPI) carries the moves.
  const auto back = batch::trajectory_from_json(batch::trajectory_to_json(o.trajectory()));
  size_t n = 0;
  for (size_t i = 0; i < back.size(); ++i) {
    ASSERT_EQ(back[i].moved_debris.size(), o.trajectory()[i].moved_debris.size());
    n += back[i].moved_debris.size();
  }
  EXPECT_EQ(n, 5u);
  EXPECT_TRUE(back[15].moved_debris.front().X_WP.isApprox(moves.back().second.X_WP, 1e-12));
}

TEST(ForceAngle, SquareFootprintByHand) {
  // Support square ±0.3 m, centre of mass 0.3 m high: every axis at atan(0.3/0.3) = 45°.
  const std::vector<Vec3> square = {{0.3, 0.3, 0}, {-0.3, 0.3, 0}, {-0.3, -0.3, 0}, {0.3, -0.3, 0}};
  const Vec3 g(0, 0, -9.81 * 10);
  auto fa = force_angle_stability(square, Vec3(0, 0, 0.3), g);
  ASSERT_TRUE(fa);
  EXPECT_NEAR(fa->angle_rad, core::kPi / 4, 1e-12);
  // β = θ·|d|·|f|, d the moment arm: 0.3·sin 45° · √2 = 0.3 m... |d| = |l|·sin θ = 0.3.
  EXPECT_NEAR(fa->measure_Nm, core::kPi / 4 * 0.3 * 98.1, 1e-9);
  // Centre of mass moved 0.2 m forward: the front axis is at atan(0.1/0.3).
  fa = force_angle_stability(square, Vec3(0.2, 0, 0.3), g);
  EXPECT_NEAR(fa->angle_rad, std::atan(0.1 / 0.3), 1e-12);
  // Beyond the front edge: negative, tipping.
  fa = force_angle_stability(square, Vec3(0.4, 0, 0.3), g);
  EXPECT_NEAR(fa->angle_rad, -std::atan(0.1 / 0.3), 1e-12);
  // Two points are a line, not a polygon.
  EXPECT_FALSE(force_angle_stability({{0, 0, 0}, {1, 0, 0}}, Vec3(0, 0, 1), g));
}

}  // namespace
}  // namespace crawlbench::batch
