#pragma once
/// The belt contact model, one contact point at a time: how a driven belt pushes on what it
/// touches. Pure geometry on Eigen vectors (no Bullet), so each case can be tested on a
/// hand-made contact; sim::World applies the result to Bullet's manifold points before every
/// solve (btSequentialImpulseConstraintSolver honours a contact's friction directions and
/// target tangential velocity with SOLVER_ENABLE_FRICTION_DIRECTION_CACHING, DESIGN.md).

#include "core/frames.hpp"

namespace crawlbench::sim {

/// Parameters of the model (from PhysicsConfig).
struct BeltContactParams {
  /// Slip speed above which a belt slides, m/s, > 0.
  double slip_threshold_mps = 0.005;
  /// While sliding, the friction row across the slip is scaled by this, in [0, 1].
  double cross_slip_friction_scale = 0.2;
};

/// One contact point on a belt link, all in W.
struct BeltContactInput {
  core::Vec3 axis_W = core::Vec3::UnitY();    ///< belt circulation axis (unit)
  core::Vec3 n_out_W = -core::Vec3::UnitZ();  ///< robot's outward normal (unit, into the other)
  /// Velocity of the robot's material point at the contact relative to the other body, m/s.
  core::Vec3 v_rel_W = core::Vec3::Zero();
  double belt_speed_mps = 0.0;  ///< the belt's speed (positive drives the robot forward)
  bool had_rows = false;        ///< the point kept its rows from the last step
  bool was_sliding = false;     ///< ... and was sliding then
};

/// The two friction rows and their target velocities for one belt contact point.
struct BeltRows {
  core::Vec3 belt_direction_W = core::Vec3::Zero();  ///< t: the belt surface moves along t
  /// u: velocity the robot's point would have relative to the other body without slip, m/s.
  core::Vec3 target_velocity_W = core::Vec3::Zero();
  core::Vec3 row1_W = core::Vec3::Zero();  ///< friction row 1 (unit)
  core::Vec3 row2_W = core::Vec3::Zero();  ///< friction row 2 (length 1, or the cross scale)
  bool sliding = false;
};

/// A contact whose outward normal is closer to the belt axis than this cosine is on the belt's
/// flat side face, not its running surface: it gets plain friction and no drive. The 45-degree
/// chamfers along the belt's side edges (assets/crawler/generate_crawler.py) are part of the
/// belt: the rubber there moves with it, along axis x n_out like the running surface, so they
/// drive. The cut-off lies halfway between the chamfer (45 degrees from the axis, cos 0.707) and
/// the side face (0 degrees): cos 22.5 degrees. With the first cut-off, 0.7, the chamfers did
/// not drive, and a crawler resting on them over a piece between its tracks had no traction at
/// all: every failure of the paper's controller on light, medium and loose rubble (issue 17).
/// The side face's rubber moves too, in a direction set by where on the stadium the point is,
/// not by its normal; it is left undriven (its contacts are rare and lightly loaded).
inline constexpr double kBeltSideFaceCos = 0.92388;  // cos(22.5 deg)

/// Whether a contact with outward normal n_out on a belt with this axis is on the running
/// surface.
bool on_belt_surface(const core::Vec3& axis_W, const core::Vec3& n_out_W);

/// The rows of a contact on the running surface (on_belt_surface holds). The belt surface moves
/// along t = axis x n_out at the belt speed relative to the robot, so without slip the robot's
/// point moves at u = -speed * t relative to the ground. Gripping: rows along t and across it.
/// Sliding (slip |v_t - u| above the threshold, with hysteresis): row 1 along the slip, row 2
/// across it scaled down, so Bullet's box cone of two independent rows approximates Coulomb's
/// round cone (skid steering).
BeltRows belt_rows(const BeltContactInput& contact, const BeltContactParams& params);

/// Mechanical power the belt drive delivers through one contact, W: the belt surface moves at
/// speed * t relative to the robot and the other body pushes the robot with `force_on_robot_W`
/// (its friction part), so the drive delivers -speed * (F . t). With an impulse instead of a
/// force it gives the work of one step, J.
double belt_drive_power(const BeltRows& rows, double belt_speed_mps,
                        const core::Vec3& force_on_robot_W);

}  // namespace crawlbench::sim
