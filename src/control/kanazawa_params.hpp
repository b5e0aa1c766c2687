#pragma once
/// Parameters of the flipper controller of Kanazawa, Sato, Morita 2025 (Table 1), read from
/// `configs/controllers/kanazawa2025.yaml`. Member initialisers are Table 1's values, read as
/// DESIGN.md explains (w_f = 0.091 m; l_x, l_y are half-extents; kernels in cells).

#include "core/config_reader.hpp"

namespace crawlbench::control {

/// The robot's kinematic parameters as the controller sees them (Table 1, "Kinematics").
struct Kinematics {
  double body_length_m = 0.45;     ///< l_b, > 0
  double body_width_m = 0.45;      ///< w_b, > 0
  double flipper_length_m = 0.29;  ///< l_f, > 0: joint axis to tip pulley axis
  double flipper_width_m = 0.091;  ///< w_f, > 0: only sets the dilation width (Eq. 1, Eq. 6)
  double pulley_radius_m = 0.082;  ///< r_p, > 0 and < l_f
};

/// The 2.5D map and its filters (Table 1, "GridMap").
struct GridMapParams {
  double half_length_x_m = 0.8;  ///< l_x: the map spans ±l_x in x of frame B, > 0
  double half_width_y_m = 0.4;   ///< l_y: the map spans ±l_y in y of frame B, > 0
  double resolution_m = 0.04;    ///< α: cell size, in (0, 1]
  double crop_radius_m = 1.2;    ///< d_max: points farther in the XY plane are dropped, > 0
  int gauss_k2 = 7;  ///< k_2: h_gau2 kernel k_2, h_gau1 kernel 2·k_2+1 (Eqs. 2-3), odd, >= 1
  double gauss_sigma1_cells = 5.0;     ///< σ_1 of h_gau1, cells, > 0
  double gauss_sigma2_cells = 5.0;     ///< σ_2 of h_gau2, cells, > 0
  double mask_threshold_m = 0.03;      ///< d_th_ref of Eq. 4, >= 0
  int dilation_kx = 13;                ///< k_dx of Eq. 5/6, cells, >= 1
  int dilation_ky = 9;                 ///< k_dy of Eq. 5/6, cells, >= 1
  int reference_kx = 25;               ///< k_refx of Eq. 8, cells, odd, >= 1
  int reference_ky = 25;               ///< k_refy of Eq. 8, cells, odd, >= 1
  double reference_sigma_cells = 5.0;  ///< σ_ref of Eq. 8, cells, > 0
  double traverse_threshold_m = 0.05;  ///< d_th_trav of Eq. 10, >= 0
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
