#pragma once
/// Parameters of the flipper controller of Kanazawa, Sato, Morita 2025 (Table 1), read from
/// `configs/controllers/kanazawa2025.yaml`. Member initialisers are Table 1's values, read as
/// DESIGN.md explains (w_f = 0.091 m; l_x, l_y are half-extents; kernels in cells).

#include "core/config_reader.hpp"
#include "perception/terrain_map.hpp"

namespace crawlbench::control {

/// The robot's kinematic parameters as the controller sees them (Table 1, "Kinematics").
struct Kinematics {
  double body_length_m = 0.45;     ///< l_b, > 0
  double body_width_m = 0.45;      ///< w_b, > 0
  double flipper_length_m = 0.29;  ///< l_f, > 0: joint axis to tip pulley axis
  double flipper_width_m = 0.091;  ///< w_f, > 0: only sets the dilation width (Eq. 1, Eq. 6)
  double pulley_radius_m = 0.082;  ///< r_p, > 0 and < l_f
};

/// The 2.5D map and its filters (Table 1, "GridMap"): see perception/terrain_map.hpp.
using GridMapParams = perception::GridMapParams;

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
  double search_length_step_m = 0.02;                  ///< Algorithm 1 l' step, > 0
};

/// Everything the Kanazawa 2025 controller is configured with.
struct KanazawaParams {
  Kinematics kinematics;
  GridMapParams grid_map;
  PoseControlParams pose_control;
};

/// Reads a `kind: controller` file or block with `type: kanazawa2025`. Unknown keys, wrong
/// types and out-of-range values are reported through the node's document.
KanazawaParams read_kanazawa_params(const core::ConfigNode& node);

}  // namespace crawlbench::control
