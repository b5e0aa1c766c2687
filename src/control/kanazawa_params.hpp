#pragma once
/// Parameters of the flipper controller of Kanazawa, Sato, Morita 2025 (Table 1), read from
/// `configs/controllers/kanazawa2025.yaml`. Member initialisers are Table 1's values, read as
/// DESIGN.md explains (w_f = 0.091 m; l_x, l_y are half-extents; kernels in cells), plus the
/// choices the paper leaves open, each marked "not in the paper" or "deviation".

#include <string>

#include "core/config_reader.hpp"
#include "core/frames.hpp"
#include "perception/terrain_map.hpp"

namespace crawlbench::control {

/// The robot's kinematic parameters as the controller sees them (Table 1, "Kinematics").
struct Kinematics {
  double body_length_m = 0.45;     ///< l_b, m, > 0: front to rear flipper joints (Eq. 24)
  double body_width_m = 0.45;      ///< w_b, m, > 0: left to right flipper joints (Eq. 24)
  double flipper_length_m = 0.29;  ///< l_f, m, > 0: joint axis to tip pulley axis
  double flipper_width_m = 0.091;  ///< w_f, m, > 0: only sets the dilation width (Eq. 1, Eq. 6)
  double pulley_radius_m = 0.082;  ///< r_p, m, > 0 and < l_f
  /// Not in the paper: the centre O of the four flipper joint axes in R, m. The paper's model
  /// puts R's origin there (at pulley-axis height), which is what makes the dilated map read 0
  /// under the robot on flat ground (Eq. 16). The map frame B is placed at O.
  core::Vec3 joint_centre_R = core::Vec3::Zero();
};

/// The 2.5D map and its filters (Table 1, "GridMap"): see perception/terrain_map.hpp.
using GridMapParams = perception::GridMapParams;

/// Which pose Algorithm 1 places the flippers in.
enum class FlipperPose {
  kTarget,    ///< the target pose (paper): predicted position, target z, roll, pitch, yaw ω·Δt
  kMeasured,  ///< deviation: the measured roll and pitch at the current position and height
};

/// Body pose and flipper control (Table 1, "Controller", and Section 5).
struct PoseControlParams {
  double k_z_pitch = 0.25;                      ///< k_zθ of Eq. 17, >= 0
  double k_z_roll = 1.0;                        ///< k_zφ of Eq. 17, >= 0
  double lookahead_s = 0.05;                    ///< Δt of Eq. 11, s, >= 0
  double alpha_pitch = 0.1;                     ///< α_θ of Eq. 22, in [0, 1]
  double alpha_roll = 0.1;                      ///< α_φ of Eq. 23, in [0, 1]
  double control_rate_hz = 20.0;                ///< control period 1/rate (Section 5), in (0, 1000]
  double joint_limit_rad = 1.2217304763960306;  ///< ±70° (Section 5), in (0, π)
  double search_angle_step_rad = 0.08726646259971647;  ///< Algorithm 1 θ step, 5°, > 0
  double search_length_step_m = 0.02;                  ///< Algorithm 1 l' step, m, > 0

  /// Traversing mode's roll target φ' = gain·φ (§4.3.2.1: 0.5), in [0, 1].
  double traverse_roll_gain = 0.5;
  /// Algorithm 1 line 3 caps the upward search at 70° in B, rad, in (0, π/2].
  double search_upper_bound_rad = 1.2217304763960306;
  /// Deviation: Algorithm 1 searches l' from l_f down to max(r_p, this), m, >= 0. The paper
  /// searches down to r_p; when the target pose puts a joint inside the dilated terrain (the
  /// smoothed reference cuts stair corners) every angle then "touches" and the flipper jumps
  /// to its upper bound (DESIGN.md, prototype). 0 keeps the paper's r_p. 0.12 m, not more:
  /// the root of a rear flipper must see a step's top edge as the joint nears it, or the
  /// flipper stays at -70° behind the riser and hooks the edge. At 0.15 m (l' down to 0.17)
  /// the 0.30 m step stalled on top for 8 s at mu = 0.8 and 1.0, each rear flipper pressed on
  /// the corner with ~100 N. Measured (oracle, seed 1): at 0.12 m the 0.20/0.30/0.40 m steps
  /// and the oblique step are climbed at mu = 1.0-1.5 and the 45° stairs at 1.2-1.5, but at
  /// mu = 0.8 the 0.30, 0.40 m and oblique steps get stuck (0.30 m, oblique: also at 0.10 m); 0
  /// (the paper's r_p) climbs them at 0.8 too, while the stairs then need mu = 1.5 and pitch to
  /// 57°. configs/suites/paper.yaml runs at mu = 1.5.
  double search_min_length_m = 0.12;
  /// Deviation: a search point touches when it is at most this far above h_med, m, >= 0.
  /// Without it, flat ground sits exactly at the contact test and the result flips between
  /// 0° and −5° with millimetres of map noise.
  double contact_tolerance_m = 0.005;
  /// Not in the paper: θ_ref and φ_ref (Eqs. 20-21) are the gradient of h_ref at the predicted
  /// centre, by central differences over ± this span, m, > 0.
  double gradient_half_span_m = 0.04;
  /// Deviation: Eqs. 22-23 smooth the targets in traversing mode too (the paper states them
  /// under driving mode; without them the 5°-quantised targets jump 25-50° a tick).
  bool smooth_in_traversing = true;
  /// Optional deviation (0 = the paper): after a mode switch, keep the mode at least this long,
  /// s, >= 0. Eq. 15 on one cell chatters about once per stair.
  double mode_min_dwell_s = 0.0;
  /// Optional deviation (0 = the paper): leave traversing mode only when h_d_ref at the centre
  /// drops to d_th_trav − this, m, >= 0 (hysteresis on Eq. 10).
  double mode_hysteresis_m = 0.0;
  /// Which pose Algorithm 1 uses (paper: the target).
  FlipperPose flipper_pose = FlipperPose::kTarget;
};

/// Everything the Kanazawa 2025 controller is configured with.
struct KanazawaParams {
  Kinematics kinematics;
  GridMapParams grid_map;
  PoseControlParams pose_control;
};

/// Reads a `kinematics:` block (every key optional).
Kinematics read_kinematics(const core::ConfigNode& node);

/// Reads a `kind: controller` file or block with `type: kanazawa2025` (or `synchronized_2d`,
/// which has the same parameters). Unknown keys, wrong types and out-of-range values are
/// reported through the node's document.
KanazawaParams read_kanazawa_params(const core::ConfigNode& node);

}  // namespace crawlbench::control
