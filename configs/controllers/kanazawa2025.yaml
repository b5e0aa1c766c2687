# The flipper controller of Kanazawa, Sato, Morita 2025, with the parameters of its Table 1.
# Units are in the key names; see src/control/kanazawa_params.hpp for ranges.
kind: controller
type: kanazawa2025

kinematics:
  body_length_m: 0.45      # l_b
  body_width_m: 0.45       # w_b
  flipper_length_m: 0.29   # l_f
  flipper_width_m: 0.091   # w_f (printed as 9.1 in Table 1)
  pulley_radius_m: 0.082   # r_p

grid_map:
  half_length_x_m: 0.8     # l_x (half-extent: flipper tips reach 0.515 m)
  half_width_y_m: 0.4      # l_y
  resolution_m: 0.04       # α
  crop_radius_m: 1.2       # d_max (not given in the paper)
  gauss_k2: 7              # k_2; h_gau1 uses 2·k_2+1 = 15
  gauss_sigma1_cells: 5.0  # σ_1
  gauss_sigma2_cells: 5.0  # σ_2
  mask_threshold_m: 0.03   # d_th_ref
  dilation_kx: 13          # k_dx = (l_b/2 + l_f)/α
  dilation_ky: 9           # k_dy
  reference_kx: 25         # k_refx
  reference_ky: 25         # k_refy
  reference_sigma_cells: 5.0  # σ_ref
  traverse_threshold_m: 0.05  # d_th_trav

pose_control:
  k_z_pitch: 0.25          # k_zθ
  k_z_roll: 1.0            # k_zφ
  lookahead_s: 0.05        # Δt
  alpha_pitch: 0.1         # α_θ
  alpha_roll: 0.1          # α_φ
  control_rate_hz: 20      # Section 5
  joint_limit_deg: 70      # Section 5
  search_angle_step_deg: 5 # Algorithm 1
  search_length_step_m: 0.02  # Algorithm 1
