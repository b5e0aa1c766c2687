#include "sim/belt_contact.hpp"

#include <cmath>

namespace crawlbench::sim {

bool on_belt_surface(const core::Vec3& axis_W, const core::Vec3& n_out_W) {
  return std::abs(axis_W.dot(n_out_W)) < kBeltSideFaceCos;
}

BeltRows belt_rows(const BeltContactInput& c, const BeltContactParams& params) {
  BeltRows rows;
  // |axis x n_out| >= sqrt(1 - kBeltSideFaceCos^2) = 0.38 on the running surface and its
  // chamfers, so t is well defined there.
  rows.belt_direction_W = c.axis_W.cross(c.n_out_W).normalized();
  const core::Vec3& t = rows.belt_direction_W;
  rows.target_velocity_W = -c.belt_speed_mps * t;
  const core::Vec3 v_tangential = c.v_rel_W - c.n_out_W * c.n_out_W.dot(c.v_rel_W);
  const core::Vec3 slip = v_tangential - rows.target_velocity_W;
  const double slip_speed = slip.norm();
  // Hysteresis: a sliding point keeps sliding until its slip falls below half the threshold,
  // so points near the threshold do not chatter between the modes.
  const bool was_sliding = c.had_rows && c.was_sliding;
  rows.sliding = slip_speed > params.slip_threshold_mps ||
                 (was_sliding && slip_speed > 0.5 * params.slip_threshold_mps);
  if (rows.sliding) {
    rows.row1_W = slip / slip_speed;
    rows.row2_W = c.n_out_W.cross(rows.row1_W) * params.cross_slip_friction_scale;
  } else {
    rows.row1_W = t;
    rows.row2_W = c.n_out_W.cross(t);
  }
  return rows;
}

double belt_drive_power(const BeltRows& rows, double belt_speed_mps,
                        const core::Vec3& force_on_robot_W) {
  return -belt_speed_mps * force_on_robot_W.dot(rows.belt_direction_W);
}

}  // namespace crawlbench::sim
