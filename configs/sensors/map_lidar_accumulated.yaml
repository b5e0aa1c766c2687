# Map source 'lidar_accumulated' (src/sensors/map_source.hpp): where perception's point cloud comes from.
kind: map_source
type: lidar_accumulated
accumulation:
  horizon_s: 2.0
  crop_radius_m: 2.0     # nothing beyond is stored or delivered
  voxel_size_m: 0.02     # newest point per 2 cm voxel; 0 keeps every point
  drift:                 # all zero: odometry is the simulation's true motion
    scale_error: 0.0
    position_noise_m_per_sqrt_m: 0.0
    yaw_noise_deg_per_sqrt_m: 0.0
    yaw_bias_deg_per_m: 0.0
