# Map source 'lidar_accumulated' with odometry that drifts like a tracked robot's: 2 % distance
# error, 1 cm/√m position and 0.5°/√m yaw random walk, 1°/m systematic yaw drift (track slip).
kind: map_source
type: lidar_accumulated
accumulation:
  horizon_s: 2.0
  drift:
    scale_error: 0.02
    position_noise_m_per_sqrt_m: 0.01
    yaw_noise_deg_per_sqrt_m: 0.5
    yaw_bias_deg_per_m: 1.0
