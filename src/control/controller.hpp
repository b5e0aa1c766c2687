#pragma once
/// The flipper controller interface: what every controller (the paper's and the baselines)
/// sees and returns at one control tick. It sees only what a robot sees — a point cloud in R,
/// the IMU's roll and pitch, the joints and a velocity command — never ground truth.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "control/kanazawa_params.hpp"
#include "core/frames.hpp"
#include "core/point_cloud.hpp"
#include "perception/grid_map.hpp"

namespace crawlbench::control {

/// Flipper order everywhere: LF, LB, RF, RB (core::kFlipperNames).
enum class Flipper : int { kLF = 0, kLB = 1, kRF = 2, kRB = 3 };
inline constexpr std::array<Flipper, 4> kFlippers = {Flipper::kLF, Flipper::kLB, Flipper::kRF,
                                                     Flipper::kRB};
/// One value per flipper, in the order LF, LB, RF, RB.
using FlipperArray = std::array<double, 4>;

inline bool is_front(Flipper f) { return f == Flipper::kLF || f == Flipper::kRF; }
inline bool is_left(Flipper f) { return f == Flipper::kLF || f == Flipper::kLB; }
/// σ_f of Eq. 25: +1 front, −1 rear.
inline double sigma(Flipper f) { return is_front(f) ? 1.0 : -1.0; }
std::string_view flipper_name(Flipper f);

/// A velocity command in R: forward speed and yaw rate (§4.3.1, V^R = [v_x 0 0 | 0 0 ω_z]).
struct VelocityCommand {
  double v_mps = 0.0;        ///< forward speed along R's x, m/s
  double omega_radps = 0.0;  ///< yaw rate about R's z, rad/s, positive turns left
};

/// Everything a controller gets at one tick.
struct ControlInput {
  double time_s = 0.0;  ///< simulation time of this tick, s
  /// The latest cloud from the map source, points in R; not owned. Null: no map this tick
  /// (map-based controllers then keep their previous targets).
  const core::PointCloud* cloud = nullptr;
  double roll_rad = 0.0;            ///< IMU roll φ of R (REP 103, left side up positive), rad
  double pitch_rad = 0.0;           ///< IMU pitch θ of R (REP 103, nose down positive), rad
  FlipperArray joint_angles_rad{};  ///< measured joint angles, tip up positive, rad
  FlipperArray joint_velocities_radps{};  ///< measured joint rates, rad/s
  VelocityCommand command;                ///< from the command source
  /// The robot's geometry (from its model). Null: the controller's configured kinematics.
  const Kinematics* kinematics = nullptr;
};

/// The mode of §4.3.2 (Eq. 15); baselines without modes report kNone.
enum class Mode : int { kNone = 0, kDriving = 1, kTraversing = 2 };
std::string_view mode_name(Mode mode);

/// The target body pose in B (Eqs. 14-23) as Algorithm 1 uses it.
struct BodyPoseTarget {
  core::Vec3 p_B = core::Vec3::Zero();  ///< predicted centre x, y (Eqs. 11-12) and target z, m
  double roll_rad = 0.0;                ///< φ_target (smoothed), rad
  double pitch_rad = 0.0;               ///< θ_target (smoothed), rad
  double yaw_rad = 0.0;                 ///< ω·Δt: heading change over the look-ahead, rad
  double raw_roll_rad = 0.0;            ///< φ' before smoothing, rad
  double raw_pitch_rad = 0.0;           ///< θ' before smoothing, rad
};

/// Map reads behind ReferencePoints: the centre and four reference points in the reference
/// layer (Eq. 14) and the four in the Gauss-2 layer (Eqs. 18-19).
inline constexpr int kReferenceReadsPerTick = 9;

/// The reference points of Eq. 13 in B and the heights read at them.
struct ReferencePoints {
  core::Vec3 center_B = core::Vec3::Zero();  ///< x, y of Eq. 12; z = h_ref there (Eq. 14), m
  core::Vec2 front_B = core::Vec2::Zero(), back_B = core::Vec2::Zero();
  core::Vec2 left_B = core::Vec2::Zero(), right_B = core::Vec2::Zero();
  double h_ref_front = 0, h_ref_back = 0, h_ref_left = 0, h_ref_right = 0;      ///< m
  double h_gau2_front = 0, h_gau2_back = 0, h_gau2_left = 0, h_gau2_right = 0;  ///< m
  /// How many of the reads found no data (and used 0: the height of the robot's origin).
  int missing_reads = 0;
};

/// The outcome of Algorithm 1 for one flipper.
struct FlipperSearchResult {
  double joint_angle_rad = 0.0;   ///< the chosen joint angle, tip up positive, within limits
  double angle_B_rad = 0.0;       ///< the same as an angle from B's horizontal (θ_max of Alg. 1)
  double contact_length_m = 0.0;  ///< l'_f: the l' of the last contact found
  bool contact = false;           ///< false: no point touched, the flipper goes to its lowest
  /// No point touched and some searched points had no map data: the terrain there is
  /// unknown, not absent (KanazawaController then holds the flipper; see its tick()).
  bool unknown = false;
};

/// What the recorder may look at after a tick. Cheap to copy: the map is shared.
struct Introspection {
  BodyPoseTarget target;
  ReferencePoints reference;
  std::array<FlipperSearchResult, 4> flippers{};  ///< LF, LB, RF, RB
  /// The map of this tick with every layer (null for map-less controllers). A fresh map per
  /// tick: holding on to it is safe.
  std::shared_ptr<const perception::GridMap> map;
};

/// What a controller returns at one tick.
struct ControlOutput {
  FlipperArray joint_targets_rad{};  ///< LF, LB, RF, RB, tip up positive, within the limits
  /// Set when the controller wants the belts at another speed than the command, m/s.
  std::optional<double> belt_speed_override_mps;
  Mode mode = Mode::kNone;
  Introspection introspection;
};

/// A flipper controller: one instance per trial (it holds per-trial state). Not thread-safe;
/// distinct instances are independent.
class FlipperController {
 public:
  virtual ~FlipperController() = default;
  /// The catalog name ("kanazawa2025", "fixed", ...).
  virtual std::string_view name() const = 0;
  /// One control tick. Ticks come in increasing time.
  virtual ControlOutput tick(const ControlInput& input) = 0;
  /// Forgets the per-trial state (smoothing memory, mode, integrators).
  virtual void reset() = 0;
};

}  // namespace crawlbench::control
