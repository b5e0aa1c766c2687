#pragma once
/// One Bullet world holding one crawler on one terrain (data side of the model/data split):
/// rigid bodies joined by hinges, belts that drive through contact anywhere along their surface,
/// flipper joints under PD position control, contact classification for the metrics, and
/// divergence detection. One world per thread; worlds share no Bullet objects and use no
/// globals (no gContactAddedCallback), so they may run concurrently and deterministically.

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "core/robot_part.hpp"
#include "robot/robot_model.hpp"
#include "sim/energy_audit.hpp"
#include "sim/physics_config.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::sim {

/// The world's physics went wrong (NaN, runaway velocity, robot fell through the terrain).
/// The world stays in the diverged state; every further step() throws again.
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using core::RobotPart;  ///< which part of the robot touches the terrain

/// One robot-terrain (or robot-debris) contact point after a step.
struct Contact {
  RobotPart part = RobotPart::kHull;
  int link = -1;                         ///< index into RobotModel::links
  int flipper = -1;                      ///< 0..3 (LF, LB, RF, RB) for flipper parts, else -1
  core::Vec3 p_W = core::Vec3::Zero();   ///< the contact point on the terrain, W
  core::Vec3 n_W = core::Vec3::UnitZ();  ///< terrain normal at p_W, pointing to the robot, W
  double normal_impulse_Ns = 0.0;        ///< normal impulse of the last step, N s (>= 0)
  double depth_m = 0.0;                  ///< penetration, m (>= 0 when touching)
  bool with_loose_piece = false;         ///< the other body is a loose piece, not static terrain
  core::TerrainFeature feature = core::TerrainFeature::kFace;  ///< what of the terrain it touches
};

/// State of one joint. Angles follow the URDF axis; for the crawler's flippers positive raises
/// the tip.
struct JointState {
  double angle_rad = 0.0;
  double velocity_radps = 0.0;
  double torque_Nm = 0.0;  ///< torque of the actuator and the limit on the child link, N m
};

/// Velocity of the robot frame R: linear velocity of R's origin and angular velocity, both in W.
struct Twist {
  core::Vec3 v_W = core::Vec3::Zero();
  core::Vec3 w_W = core::Vec3::Zero();
};

class World {
 public:
  /// Builds the world. The robot's root link frame R starts at X_WR_start with the flippers at
  /// `flipper_angles_rad` (LF, LB, RF, RB; targets start there too). For the crawler on flat
  /// ground at height z, X_WR_start at z + r_p + ~0.003 lets it settle without a drop.
  /// Throws core::InputError for a model the world cannot build (prismatic joints, no mass,
  /// a model without robot.yaml) and for an empty terrain.
  World(const robot::RobotModel& model, const terrain::TerrainMesh& terrain,
        const PhysicsConfig& config, const core::Pose& X_WR_start,
        const std::array<double, 4>& flipper_angles_rad = {0.0, 0.0, 0.0, 0.0});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Skid steering: left/right belt speeds v -/+ omega * tread / 2 (clamped to the belt limit);
  /// flipper belts run with their side. v in m/s along R's x, omega in rad/s about R's z.
  void set_velocity_command(double v_mps, double omega_radps);
  /// Sets the belt speeds directly, m/s (clamped to the belt limit).
  void set_belt_speeds(double left_mps, double right_mps);
  /// Flipper angle targets LF, LB, RF, RB, rad (clamped to the joint limits).
  void set_flipper_targets(const std::array<double, 4>& angles_rad);

  /// One physics step of config.dt_s. Throws DivergenceError (and stays diverged).
  void step();
  /// Steps until time_s() has advanced by `duration_s` (rounded to whole steps). Throws
  /// std::invalid_argument for a negative or non-finite duration, and for a positive one
  /// shorter than half a step, which would run no step at all.
  void advance(double duration_s);

  double time_s() const;
  int64_t step_count() const;
  double dt_s() const;

  /// Pose of the robot frame R (root link) in W.
  core::Pose X_WR() const;
  Twist twist() const;
  /// Flipper joints LF, LB, RF, RB.
  std::array<JointState, 4> flipper_states() const;
  /// Every joint of the model, as in RobotModel::joints (fixed joints read 0).
  std::vector<JointState> joint_states() const;
  /// Pose of every link in W, as in RobotModel::links (collision triangles of a link are in
  /// RobotModel::links[i].collisions[k].vertices_L).
  std::vector<core::Pose> link_poses_W() const;
  /// The same into a caller's buffer (resized to the link count), so a per-step loop does not
  /// allocate.
  void link_poses_W(std::vector<core::Pose>& X_WL) const;
  /// Poses of the terrain's loose pieces in W (frame P of each LoosePiece).
  std::vector<core::Pose> loose_piece_poses_W() const;
  /// The same into a caller's buffer (resized to the piece count), for per-step loops.
  void loose_piece_poses_W(std::vector<core::Pose>& X_WP) const;
  /// Robot contacts of the last step.
  const std::vector<Contact>& contacts() const;
  /// Current left and right belt speeds, m/s (they follow the command at the belt
  /// acceleration limit of robot.yaml).
  std::array<double, 2> belt_speeds() const;
  /// Total mass of the robot, kg.
  double robot_mass_kg() const;

  /// The physics plausibility audit, updated every step: the robot's and the debris'
  /// mechanical energy against the work of the flipper joints and the belt drive.
  const EnergyAudit& energy_audit() const;
  /// One injection in words: when, how much beyond the actuators' work, over what time, and
  /// which bodies gained the energy ("t = 10.80 s: 152 J ... (flipper_rb +90 J, ...)").
  std::string describe(const EnergyInjection& injection) const;

  bool diverged() const;
  /// Why the world diverged ("" if it did not).
  const std::string& divergence_reason() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crawlbench::sim
