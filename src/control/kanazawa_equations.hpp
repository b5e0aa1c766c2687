#pragma once
/// The equations of Kanazawa et al. 2025 §4.3-4.4 as small pure functions, each testable on
/// hand-made maps: reference points (Eqs. 11-14), mode (Eq. 15), traversing (Eqs. 16-17),
/// driving (Eqs. 18-21), smoothing (Eqs. 22-23) and flipper contact search (Algorithm 1 with
/// Eqs. 24-25). Angles follow REP 103 (pitch > 0 nose down, roll > 0 left side up); joint
/// angles are tip up positive.

#include "control/controller.hpp"
#include "control/kanazawa_params.hpp"
#include "perception/grid_map.hpp"

namespace crawlbench::control {

/// Eq. 11: displacement of the robot centre in R after dt under (v, ω), [x, y] in m. Uses the
/// ω → 0 limit [v·dt, 0] (by its Taylor series for |ω·dt| < 1e-4, so there is no jump).
core::Vec2 predicted_displacement(double v_mps, double omega_radps, double dt_s);

/// Eqs. 12-14 and 13: the predicted centre (x, y in B from the displacement of Eq. 11 turned
/// by R_BR = Ry(pitch)·Rx(roll), z = h_ref there), the four edge points of Eq. 13 (offsets
/// along B's axes, as printed), and h_ref and h_gau2 at them (bilinear, see GridMap::
/// interpolate). A read without data counts as 0, the height of the robot's origin.
ReferencePoints reference_points(const perception::GridMap& map, const VelocityCommand& command,
                                 double dt_s, double roll_rad, double pitch_rad,
                                 const Kinematics& kinematics);

/// Eq. 16: traversing pitch from the front and back h_ref (relative to the robot's origin),
/// rad. Front higher or equal: −atan(h_front/(l_b/2)) (nose up); else atan(h_back/(l_b/2)).
double traversing_pitch(double h_front, double h_back, double body_length_m);

/// Eq. 17: the body height offset k_zθ·l_b/2·|sin θ'| + k_zφ·w_b/2·|sin φ'|, m.
double traversing_height_offset(double pitch_rad, double roll_rad, const Kinematics& kinematics,
                                const PoseControlParams& params);

/// Driving-mode angles (Eqs. 18-21).
struct DrivingAngles {
  double pitch_rad = 0.0;                                      ///< θ' of Eq. 20
  double roll_rad = 0.0;                                       ///< φ' of Eq. 21
  double pitch_clearance_rad = 0.0, roll_clearance_rad = 0.0;  ///< Eqs. 18-19
  double pitch_ref_rad = 0.0, roll_ref_rad = 0.0;              ///< gradient of h_ref at the centre
};
/// Eqs. 18-21. θ_ref = −atan(∂h_ref/∂x), φ_ref = atan(∂h_ref/∂y) at the predicted centre by
/// central differences over ±params.gradient_half_span_m (the paper says only "the gradient at
/// the reference layer"); each of θ', φ' takes whichever of clearance and ref is smaller in
/// magnitude.
DrivingAngles driving_angles(const perception::GridMap& map, const ReferencePoints& reference,
                             const Kinematics& kinematics, const PoseControlParams& params);

/// Eqs. 22-23: α·x' + (1 − α)·x_prev.
inline double smooth(double value, double previous, double alpha) {
  return alpha * value + (1.0 - alpha) * previous;
}

/// The pose of R (the joint centre O) in B that Algorithm 1 places the flippers in.
struct FlipperPoseInB {
  core::Vec3 p_B = core::Vec3::Zero();
  core::Mat3 R_BR = core::Mat3::Identity();
  double pitch_rad = 0.0;  ///< the pitch of R_BR, for Algorithm 1's angle bounds (lines 2-3)
};

/// Algorithm 1 for one flipper. The joint is at p_f^R = [σ·l_b/2, ±w_b/2, 0] (Eq. 24). For
/// θ from θ_initial = min(L − σ·pitch, upper_bound) down to −L − σ·pitch (the joint limits ±L
/// seen from B: the paper's lines 2-3 with the pitch sign of the rear flippers flipped, because
/// a rear flipper's angle from B's horizontal is its joint angle + pitch, a front one's is its
/// joint angle − pitch) in steps of 5°, and l' from l_f down to max(r_p, min_length) in steps
/// of 0.02 m, the search point s^R = p_f^R + l'·[σ cos θ_j, 0, sin θ_j] with joint angle
/// θ_j = θ + σ·pitch is taken to B by the pose (Eq. 25, line 8: with roll and yaw this is
/// exact; with neither it is p_f^B + [σ l' cos θ, 0, l' sin θ]) and touches when its z is at
/// most h_med + tolerance (line 9; no data and outside the map do not touch). The highest θ
/// that touches wins (line 10); with no touch the flipper takes the lowest angle (line 2).
FlipperSearchResult search_flipper(const perception::GridMap& map, const FlipperPoseInB& pose,
                                   Flipper flipper, const Kinematics& kinematics,
                                   const PoseControlParams& params);

}  // namespace crawlbench::control
