# The os0-64 LiDAR preset. Any field of src/sensors/lidar_config.hpp may be overridden here
# (units in the key names; degrees only in keys ending in _deg). The mount pose comes from the
# robot's URDF (lidar_link), not from this file.
kind: lidar
preset: os0-64
# The default sensor; these are its preset values, written out as an example of overrides.
horizontal_resolution_deg: 0.3515625   # 360° / 1024 columns
rotation_rate_hz: 10
min_range_m: 0.3
max_range_m: 50
range_noise_stddev_m: 0.015
angular_jitter_stddev_deg: 0.0
dropout_probability: 0.0
rolling_shutter: false
drop_self_returns: true
range_median_columns: 1      # 1 = off; 5-11 denoise the ranges (src/sensors/README.md)
range_median_gate_m: 0.06
