#include "control/kanazawa_equations.hpp"

#include <algorithm>
#include <cmath>

namespace crawlbench::control {

using perception::Layer;

core::Vec2 predicted_displacement(double v, double omega, double dt) {
  const double a = omega * dt;
  if (std::abs(a) < 1e-4) {
    // Eq. 11's ω → 0 limit by Taylor series: sin(a)/ω = dt(1 − a²/6), (1 − cos a)/ω = dt(a/2 −
    // a³/24); the neglected terms are below 1e-17 relative.
    return {v * dt * (1.0 - a * a / 6.0), v * dt * (a / 2.0 - a * a * a / 24.0)};
  }
  return {v / omega * std::sin(a), v / omega * (1.0 - std::cos(a))};  // Eq. 11
}

namespace {

double read_or_zero(const perception::GridMap& map, Layer layer, const core::Vec2& p,
                    int& missing) {
  const auto value = map.interpolate(layer, p.x(), p.y());
  if (!value) {
    // No data (or off the map): read as the height of the robot's origin, i.e. level ground.
    ++missing;
    return 0.0;
  }
  return *value;
}

}  // namespace

ReferencePoints reference_points(const perception::GridMap& map, const VelocityCommand& command,
                                 double dt, double roll, double pitch, const Kinematics& k) {
  ReferencePoints r;
  const core::Vec2 d_R = predicted_displacement(command.v_mps, command.omega_radps, dt);
  // Eq. 12: p_R^B(Δt) = p_R^B(0) + R_RB·Δp, p_R^B(0) = 0 (B sits at the robot's origin).
  const core::Vec3 d_B = core::rot_y(pitch) * core::rot_x(roll) * core::Vec3(d_R.x(), d_R.y(), 0);
  const core::Vec2 c(d_B.x(), d_B.y());
  // Eq. 13: offsets along B's axes as printed (not turned by the ω·Δt heading change, which
  // is 0.6° at ω = 0.2 rad/s and Δt = 0.05 s).
  r.front_B = c + core::Vec2(k.body_length_m / 2, 0);
  r.back_B = c - core::Vec2(k.body_length_m / 2, 0);
  r.left_B = c + core::Vec2(0, k.body_width_m / 2);
  r.right_B = c - core::Vec2(0, k.body_width_m / 2);
  int& miss = r.missing_reads;
  // Eq. 14.
  r.center_B = core::Vec3(c.x(), c.y(), read_or_zero(map, Layer::kReference, c, miss));
  r.h_ref_front = read_or_zero(map, Layer::kReference, r.front_B, miss);
  r.h_ref_back = read_or_zero(map, Layer::kReference, r.back_B, miss);
  r.h_ref_left = read_or_zero(map, Layer::kReference, r.left_B, miss);
  r.h_ref_right = read_or_zero(map, Layer::kReference, r.right_B, miss);
  r.h_gau2_front = read_or_zero(map, Layer::kGauss2, r.front_B, miss);
  r.h_gau2_back = read_or_zero(map, Layer::kGauss2, r.back_B, miss);
  r.h_gau2_left = read_or_zero(map, Layer::kGauss2, r.left_B, miss);
  r.h_gau2_right = read_or_zero(map, Layer::kGauss2, r.right_B, miss);
  return r;
}

double traversing_pitch(double h_front, double h_back, double l_b) {
  // Eq. 16.
  if (h_front >= h_back) return -std::atan(h_front / (l_b / 2));
  return std::atan(h_back / (l_b / 2));
}

double traversing_height_offset(double pitch, double roll, const Kinematics& k,
                                const PoseControlParams& p) {
  // Eq. 17.
  return p.k_z_pitch * k.body_length_m / 2 * std::abs(std::sin(pitch)) +
         p.k_z_roll * k.body_width_m / 2 * std::abs(std::sin(roll));
}

DrivingAngles driving_angles(const perception::GridMap& map, const ReferencePoints& r,
                             const Kinematics& k, const PoseControlParams& p) {
  DrivingAngles a;
  // Eqs. 18-19.
  a.pitch_clearance_rad = -std::atan((r.h_gau2_front - r.h_gau2_back) / k.body_length_m);
  a.roll_clearance_rad = std::atan((r.h_gau2_left - r.h_gau2_right) / k.body_width_m);
  // "The gradient at the reference layer": central differences at the predicted centre.
  const double s = p.gradient_half_span_m;
  const core::Vec2 c(r.center_B.x(), r.center_B.y());
  int unused = 0;
  const double dhdx = (read_or_zero(map, Layer::kReference, c + core::Vec2(s, 0), unused) -
                       read_or_zero(map, Layer::kReference, c - core::Vec2(s, 0), unused)) /
                      (2 * s);
  const double dhdy = (read_or_zero(map, Layer::kReference, c + core::Vec2(0, s), unused) -
                       read_or_zero(map, Layer::kReference, c - core::Vec2(0, s), unused)) /
                      (2 * s);
  a.pitch_ref_rad = -std::atan(dhdx);
  a.roll_ref_rad = std::atan(dhdy);
  // Eqs. 20-21.
  a.pitch_rad = std::abs(a.pitch_clearance_rad) < std::abs(a.pitch_ref_rad) ? a.pitch_clearance_rad
                                                                            : a.pitch_ref_rad;
  a.roll_rad = std::abs(a.roll_clearance_rad) < std::abs(a.roll_ref_rad) ? a.roll_clearance_rad
                                                                         : a.roll_ref_rad;
  return a;
}

FlipperSearchResult search_flipper(const perception::GridMap& map, const FlipperPoseInB& pose,
                                   Flipper f, const Kinematics& k, const PoseControlParams& p) {
  const double sg = sigma(f);
  const double limit = p.joint_limit_rad;
  // Eq. 24.
  const core::Vec3 p_f_R(sg * k.body_length_m / 2, (is_left(f) ? 1.0 : -1.0) * k.body_width_m / 2,
                         0.0);
  // Lines 2-3, with the pitch sign of the rear flippers flipped (see the header).
  const double theta_lowest = -limit - sg * pose.pitch_rad;
  const double theta_initial = std::min(limit - sg * pose.pitch_rad, p.search_upper_bound_rad);
  const double l_min = std::max(k.pulley_radius_m, p.search_min_length_m);
  constexpr double kEps = 1e-9;

  FlipperSearchResult result;
  result.angle_B_rad = theta_lowest;
  // Lines 5-14: the highest θ at which any l' touches; searched top-down, so the first hit is
  // the answer (the paper's θ_max = max over hits).
  bool found = false;
  for (int a = 0; !found; ++a) {
    const double theta = theta_initial - a * p.search_angle_step_rad;
    if (theta < theta_lowest - kEps) break;
    const double theta_joint = theta + sg * pose.pitch_rad;
    const core::Vec3 direction_R(sg * std::cos(theta_joint), 0.0, std::sin(theta_joint));
    for (int b = 0;; ++b) {
      const double length = k.flipper_length_m - b * p.search_length_step_m;
      if (length < l_min - kEps) break;
      // Eq. 25 and line 8.
      const core::Vec3 s_B = pose.p_B + pose.R_BR * (p_f_R + length * direction_R);
      const auto h = map.at(Layer::kMedian, s_B.x(), s_B.y());
      if (!h) result.unknown = true;
      // Line 9, with a small tolerance.
      if (h && s_B.z() <= *h + p.contact_tolerance_m) {
        result.angle_B_rad = theta;
        result.contact_length_m = length;
        result.contact = true;
        found = true;
        break;
      }
    }
  }
  if (found) result.unknown = false;
  result.joint_angle_rad = std::clamp(result.angle_B_rad + sg * pose.pitch_rad, -limit, limit);
  return result;
}

}  // namespace crawlbench::control
