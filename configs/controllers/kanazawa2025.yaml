# The flipper controller of Kanazawa, Sato, Morita 2025, with the parameters of its Table 1.
# Units are in the key names or comments; ranges as read by src/control/kanazawa_params.cpp and
# src/perception/terrain_map.cpp. Keys marked "not in the paper" or "deviation" are choices
# where the paper is silent (see src/control/README.md). A suite may override any key.
kind: controller
type: kanazawa2025

kinematics:                # Table 1 "Kinematics"; the robot model's values replace these
  body_length_m: 0.45      # l_b, m, > 0 (front to rear joints)
  body_width_m: 0.45       # w_b, m, > 0 (left to right joints)
  flipper_length_m: 0.29   # l_f, m, > r_p
  flipper_width_m: 0.091   # w_f, m, > 0 (printed as 9.1 in Table 1)
  pulley_radius_m: 0.082   # r_p, m, > 0
  joint_centre_R_m: [0.0, 0.0, 0.0]  # not in the paper: joint-axis centre in R, m, each in [-2, 2]

grid_map:                  # Table 1 "GridMap"
  half_length_x_m: 0.8     # l_x, m, > 0 (half-extent: flipper tips reach 0.515 m)
  half_width_y_m: 0.4      # l_y, m, > 0
  resolution_m: 0.04       # α, m, in (0, 1]
  crop_radius_m: 1.2       # d_max, m, > 0 (not given in the paper)
  voxel_size_m: 0.02       # voxel edge, m, in [0, 1], 0 = off (not in the paper)
  median_kernel: 3         # h_med window, cells, odd >= 1 (not in the paper)
  gauss_k2: 7              # k_2, cells, odd >= 1; h_gau1 uses 2·k_2+1 = 15
  gauss_sigma1_cells: 5.0  # σ_1, cells, > 0
  gauss_sigma2_cells: 5.0  # σ_2, cells, > 0
  mask_threshold_m: 0.03   # d_th_ref, m, >= 0
  dilation_kx: 13          # k_dx, cells, odd >= 1 (Eq. 6: (l_b/2 + l_f)/α = 12.9 -> 13)
  dilation_ky: 9           # k_dy, cells, odd >= 1 (Eq. 6: (w_b/2 + w_f)/α = 7.9 -> 9)
  reference_kx: 25         # k_refx, cells, odd >= 1
  reference_ky: 25         # k_refy, cells, odd >= 1
  reference_sigma_cells: 5.0  # σ_ref, cells, > 0
  traverse_threshold_m: 0.05  # d_th_trav, m, >= 0
  edges_need_observed_window: true  # deviation: no h_d_gau edge where h_gau1's window has unseen cells

pose_control:              # Table 1 "Controller" and Section 5
  k_z_pitch: 0.25          # k_zθ, >= 0
  k_z_roll: 1.0            # k_zφ, >= 0
  lookahead_s: 0.05        # Δt, s, >= 0
  alpha_pitch: 0.1         # α_θ, in [0, 1]
  alpha_roll: 0.1          # α_φ, in [0, 1]
  control_rate_hz: 20      # Section 5, Hz, in (0, 1000]
  joint_limit_deg: 70      # Section 5, deg, in (0, 180)
  search_angle_step_deg: 5 # Algorithm 1, deg, in (0, 45]
  search_length_step_m: 0.02  # Algorithm 1, m, > 0
  traverse_roll_gain: 0.5  # φ' = 0.5·φ (§4.3.2.1), in [0, 1]
  search_upper_bound_deg: 70  # Algorithm 1 line 3's cap, deg, in (0, 90]
  search_min_length_m: 0.12   # deviation: skip l' below this (paper: r_p; 0 = paper), m, >= 0;
                              # above 0.12 a rear flipper hooks a step edge (kanazawa_params.hpp)
  contact_tolerance_m: 0.005  # deviation: contact when within this above h_med, m, in [0, 0.1]
  gradient_half_span_m: 0.04  # not in the paper: span of the h_ref gradient, m, in (0, 1]
  smooth_in_traversing: true  # deviation: Eqs. 22-23 in traversing mode too
  mode_min_dwell_s: 0.0       # optional deviation: minimum time in a mode, s, >= 0 (0 = paper)
  mode_hysteresis_m: 0.0      # optional deviation: exit margin on d_th_trav, m, >= 0 (0 = paper)
  flipper_pose: target        # Algorithm 1's pose: target (paper) or measured
