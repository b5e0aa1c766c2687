#pragma once
/// Per-trial metrics: what the simulator reports each physics step (StepSample), the success
/// criteria of a trial, and the observer that turns the steps into an outcome and metrics.
/// Every metric is defined in src/batch/README.md, "Metrics"; the comments here repeat the
/// essentials.

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/config_reader.hpp"
#include "core/frames.hpp"
#include "core/robot_part.hpp"

namespace crawlbench::batch {

using core::RobotPart;  ///< which part of the robot a contact touches; the simulator labels each

/// One contact point between the robot and the terrain (or loose pieces) in one step.
struct ContactSample {
  RobotPart part = RobotPart::kHull;
  int flipper = -1;         ///< 0..3 = LF, LB, RF, RB for flipper parts; -1 otherwise
  core::Vec3 p_W{0, 0, 0};  ///< contact point, in W (m)
  core::Vec3 n_W{0, 0, 1};  ///< unit contact normal in W, pointing from the terrain into the robot
  double normal_impulse_Ns = 0.0;  ///< normal impulse applied in this step (N·s), >= 0
  bool on_root_link = false;       ///< on the robot's root link (the crawler's chassis)
  core::TerrainFeature feature = core::TerrainFeature::kFace;  ///< what of the terrain it touches
};

/// The state of the robot after one physics step; filled in by the simulator's trial loop.
struct StepSample {
  double time_s = 0.0;                           ///< simulated time since the trial started (s)
  core::Pose X_WR = core::Pose::Identity();      ///< pose of the robot frame R in W
  core::Vec3 v_WR_W{0, 0, 0};                    ///< linear velocity of R's origin, in W (m/s)
  core::Vec3 w_WR_W{0, 0, 0};                    ///< angular velocity of R, in W (rad/s)
  core::Vec3 p_WCm{0, 0, 0};                     ///< whole-robot centre of mass, in W (m)
  std::array<double, 4> joint_angle_rad{};       ///< flipper angles LF, LB, RF, RB (Eq. 25 sign)
  std::array<double, 4> joint_target_rad{};      ///< commanded flipper angles
  std::array<double, 4> joint_torque_Nm{};       ///< applied joint torques
  std::array<double, 4> joint_velocity_radps{};  ///< joint velocities
  std::string mode;                     ///< controller mode label ("traversing", "driving", ...)
  std::vector<ContactSample> contacts;  ///< all robot contact points of this step
  /// Pose in W of every loose piece of the terrain (frame P of terrain::LoosePiece), as
  /// World::loose_piece_poses_W(); filled only while a trajectory is recorded.
  std::vector<core::Pose> loose_piece_poses_W;
};

/// An axis-aligned region of W; each bound is optional (absent = unbounded).
struct Region {
  std::optional<double> x_min_m, x_max_m, y_min_m, y_max_m, z_min_m, z_max_m;
  bool contains(const core::Vec3& p_W) const;
  /// Horizontal (x, y) distance from p_W to the region (0 inside its x-y footprint).
  double horizontal_distance(const core::Vec3& p_W) const;
  bool bounded() const;
};

/// The `success:` block of a trial: when a trial ends and how.
struct SuccessCriteria {
  Region goal;                ///< required: success when the robot origin enters it
  double time_limit_s = 0.0;  ///< required, > 0: timeout when simulated time reaches it
  double tilt_limit_rad = 1.3962634015954636;  ///< tilt_limit_deg in (0, 180], default 80°:
                                               ///< tipped_over when the tilt exceeds it
  double stuck_distance_m = 0.05;  ///< stuck.distance_m >= 0: less progress than this ...
  double stuck_window_s = 10.0;    ///< ... in stuck.window_s > 0 seconds is stuck (0 disables)
  std::optional<Region> bounds;    ///< out_of_bounds when the robot origin leaves it
};

/// The `metrics:` block: thresholds of metric definitions.
struct MetricsConfig {
  double tilt_threshold_rad = 0.5235987755982988;  ///< tilt_threshold_deg in [0, 180], default
                                                   ///< 30°: time_above_tilt counts above it
  double collision_gap_s = 0.1;        ///< collision_gap_s >= 0: contact episodes closer than
                                       ///< this merge into one collision
  double impact_min_impulse_Ns = 0.5;  ///< impact_min_impulse_Ns >= 0: a frontal flipper
                                       ///< contact counts as an impact above this impulse
  double impact_cone_rad = 0.7853981633974483;  ///< impact_cone_deg in [0, 90], default 45°
  double divergence_speed_mps = 50.0;           ///< divergence_speed_mps > 0: faster is divergence
  double record_rate_hz = 20.0;                 ///< record_rate_hz > 0: trajectory rows per second
  double flipper_rise_rad = 0.17453292519943295;  ///< flipper_rise_deg in [0, 90], default 10°:
                                                  ///< a flipper rises when its angle exceeds it
  std::optional<Region> flipper_rise_region;      ///< flipper_rise_region: count rises only while
                                                  ///< the robot origin is inside (e.g. an ascent)
  double robot_mass_kg = 0.0;  ///< set by the runner (not YAML) for the force-angle
                               ///< measure; 0 reports the angle only
  /// Set by the runner (not YAML): where the robot origin keeps all of the robot over the
  /// terrain (its x-y extent less the robot's reach). Leaving it is out_of_bounds, starting
  /// outside it an error: past the world's edge a robot falls for the model's sake.
  std::optional<Region> terrain_footprint;
};

/// Reads `success:`; `require_all` demands goal and time_limit_s (false for partial layers).
SuccessCriteria read_success_criteria(const core::ConfigNode& node, bool require_all = true);
MetricsConfig read_metrics_config(const core::ConfigNode& node);
Region read_region(const core::ConfigNode& node);

/// How a trial ended.
enum class Outcome { kSuccess, kTippedOver, kStuck, kTimeout, kOutOfBounds, kError };
const char* to_string(Outcome outcome);
std::optional<Outcome> outcome_from_string(const std::string& text);

/// Where a loose piece of debris has moved to: its index in terrain::TerrainMesh::loose_pieces
/// and the pose of its frame P in W.
struct DebrisPose {
  int piece = 0;
  core::Pose X_WP = core::Pose::Identity();
};

/// One row of a recorded trajectory (see README, "Trajectory columns").
struct TrajectoryRow {
  double time_s = 0.0;
  core::Vec3 p_WR{0, 0, 0};
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  std::array<double, 4> joint_angle_rad{}, joint_target_rad{};
  std::string mode;
  /// The loose pieces that moved by more than kDebrisMoveThreshold_m or _rad since the row
  /// that last listed them (or since the start); a piece not listed is where it was.
  std::vector<DebrisPose> moved_debris;
};

/// How far a loose piece moves before a trajectory row lists its new pose.
inline constexpr double kDebrisMoveThreshold_m = 1e-3;
inline constexpr double kDebrisMoveThreshold_rad = 0.01;

/// How long before the end a part's contact still counts as "in contact at the end": the
/// contacts of one step flicker, those of the last second say what the robot rests on.
inline constexpr double kEndContactWindow_s = 1.0;

/// The robot when its trial ended (the step that decided the outcome, or the last one): what a
/// failure's signature is made of (analysis/failures.hpp).
struct EndState {
  double time_s = 0.0;
  core::Vec3 p_WR{0, 0, 0};                ///< robot origin in W (m)
  double roll_rad = 0.0, pitch_rad = 0.0;  ///< R in W (Rz·Ry·Rx); pitch < 0 is nose up
  std::string mode;
  std::array<double, 4> joint_angle_rad{}, joint_target_rad{};  ///< LF, LB, RF, RB
  /// The parts that touched something within kEndContactWindow_s of the end, in a fixed order:
  /// "main_belt", "hull", "sensor", then "flipper_belt.LF" ... and "flipper_side.LF" ...
  std::vector<std::string> recent_contacts;
  /// What of the terrain each of those parts touched in that time: part name -> the features
  /// ("face", "edge", "piece", "loose_piece", in that order).
  std::map<std::string, std::vector<std::string>> recent_terrain;
};

/// Every metric of one trial. Optional values are absent (JSON null) when undefined, e.g. the
/// time to goal of a trial that did not reach it, or the stability margin with no support.
struct TrialMetrics {
  double sim_time_s = 0.0;
  std::optional<double> time_to_goal_s;
  double distance_made_good_m = 0.0;
  double max_abs_pitch_rad = 0.0, p95_abs_pitch_rad = 0.0, rms_pitch_rad = 0.0;
  double max_abs_roll_rad = 0.0, p95_abs_roll_rad = 0.0, rms_roll_rad = 0.0;
  double max_tilt_rad = 0.0;
  double time_above_tilt_s = 0.0;
  std::optional<double> min_stability_angle_rad;     ///< force-angle, min over time and axes
  std::optional<double> min_force_angle_measure_Nm;  ///< β of Papadopoulos & Rey (needs mass)
  int hull_collisions = 0;
  double hull_collision_time_s = 0.0;
  double hull_peak_impulse_Ns = 0.0;
  int sensor_contacts = 0;  ///< episodes of sensor contact (also counted as hull collisions)
  /// Time with the chassis (a hull contact on the root link) touching something below the
  /// pulley axes (z < 0 in R): debris the belts should have climbed or passed under it. Long
  /// stretches of it in a stuck trial mean the body, not the controller, stopped the robot.
  double chassis_below_axle_time_s = 0.0;
  int flipper_frontal_impacts = 0;
  double flipper_peak_impact_Ns = 0.0;
  /// A flipper's side plate on the terrain: the flipper beside an obstacle rather than on it
  /// (the entrapment the paper's width-aware contact search is meant to prevent).
  int flipper_side_contacts = 0;                        ///< episodes, any flipper
  std::array<double, 4> flipper_side_contact_time_s{};  ///< LF, LB, RF, RB
  /// When each flipper (LF, LB, RF, RB) first rose above flipper_rise_deg inside
  /// flipper_rise_region: the order in which the flippers lift, e.g. RF before LF on an
  /// oblique step (the paper's Fig. 11). Absent: it never did.
  std::array<std::optional<double>, 4> flipper_first_rise_s{};
  int mode_switches = 0;
  std::map<std::string, double> time_in_mode_s;
  std::array<double, 4> flipper_travel_rad{};
  double joint_energy_J = 0.0;
  /// The physics audit (sim/energy_audit.hpp): the largest gain of the robot's and the debris'
  /// mechanical energy beyond the actuators' work within the audit window, J (>= 0), and the
  /// episodes above the tolerance. Any episode makes the trial an error: a launch is the
  /// simulator's, never the controller's.
  double energy_injected_J = 0.0;
  int nonphysical_events = 0;
  /// The controller's map reads that found no data (off the map or an empty cell), which the
  /// paper's equations take as level ground: how many, and their share of all its reads. Only
  /// for built-in map controllers (kanazawa2025: the 9 reads of Eqs. 13-14 a tick); absent for
  /// controllers whose reads the runner cannot see.
  int64_t map_missing_reads = 0;
  std::optional<double> map_missing_read_share;
  EndState end;
  size_t steps = 0;
};

/// Consumes StepSamples of one trial and decides when and how it ends.
/// Usage: `while (!observer.done()) { step(); observer.observe(sample); }` then finish().
class MetricsObserver {
 public:
  MetricsObserver(SuccessCriteria success, MetricsConfig config, bool record_trajectory);

  /// Takes one step. Returns the outcome once the trial has ended (and keeps returning it).
  std::optional<Outcome> observe(const StepSample& sample);
  bool done() const { return outcome_.has_value(); }
  /// Ends the trial as error (e.g. the simulator threw) unless it has ended already.
  void fail(const std::string& message);
  /// The physics audit's verdict, given once when the trial has ended: the largest injection,
  /// the number of episodes above the tolerance and the first one in words. With any episode
  /// the outcome becomes error (naming it and the outcome it replaced), whatever it was.
  void audit_energy(double largest_injection_J, int events, const std::string& first_event);
  /// One controller tick's map reads: `total` of them, `missing` without data.
  void map_reads(int missing, int total);

  std::optional<Outcome> outcome() const { return outcome_; }
  const std::string& message() const { return message_; }
  const std::vector<std::string>& flags() const { return flags_; }
  /// The metrics so far (percentiles are computed here).
  TrialMetrics metrics() const;
  const std::vector<TrajectoryRow>& trajectory() const { return trajectory_; }

 private:
  void end(Outcome outcome, std::string message);
  void record(const StepSample& sample, const core::RollPitchYaw& rpy);
  void update_contacts(const StepSample& sample, double dt);
  void update_stability(const StepSample& sample);

  SuccessCriteria success_;
  MetricsConfig config_;
  bool record_trajectory_;
  std::optional<Outcome> outcome_;
  std::string message_;
  std::vector<std::string> flags_;
  TrialMetrics m_;
  bool first_ = true;
  double last_time_s_ = 0.0;
  double start_distance_m_ = 0.0;
  double last_distance_m_ = 0.0;
  std::deque<std::pair<double, double>> window_;  // (time, distance to goal) over stuck window
  std::vector<double> abs_pitch_, abs_roll_;      // per step, for percentiles
  std::array<double, 4> last_joint_{};
  std::string last_mode_;
  double last_hull_contact_s_ = -1e300;
  double last_sensor_contact_s_ = -1e300;
  double last_impact_s_ = -1e300;
  double last_side_contact_s_ = -1e300;
  double next_record_s_ = 0.0;
  std::vector<core::Pose> recorded_debris_W_;  // each loose piece's last recorded pose
  std::vector<TrajectoryRow> trajectory_;
  int64_t map_reads_total_ = 0;  // map reads over the trial, for map_missing_read_share
  // When each part last touched each terrain feature (core::TerrainFeature): main belt, hull,
  // sensor, the 4 flipper belts, the 4 flipper side plates (EndState::recent_contacts and
  // recent_terrain). -inf: never.
  std::array<std::array<double, 4>, 11> last_touch_s_ = never_touched();
  static std::array<std::array<double, 4>, 11> never_touched();
};

/// The force-angle stability measure (Papadopoulos & Rey, ICRA 1996) of one configuration:
/// contact points p_W (the support polygon is the convex hull of their horizontal
/// projection), centre of mass p_WCm, net force on the robot excluding contact forces f_W
/// (m·g for a static robot). Returns the smallest signed angle θ_i over the tip-over axes
/// (rad; > 0 stable, < 0 tipping) and β = min θ_i·|d_i|·|f| (N·m), or nullopt with fewer
/// than 3 support points not on a line.
struct ForceAngle {
  double angle_rad = 0.0;
  double measure_Nm = 0.0;
};
std::optional<ForceAngle> force_angle_stability(const std::vector<core::Vec3>& contacts_W,
                                                const core::Vec3& p_WCm, const core::Vec3& f_W);

}  // namespace crawlbench::batch
