# The sensors of one world: the default LiDAR (os0-64), a slightly noisy IMU and the oracle map
# (the paper's assumption). See src/sensors/sensors_config.hpp.
kind: sensors
lidar: os0-64
imu:
  angle_noise_stddev_deg: 0.1
  rate_noise_stddev_deg_s: 0.2
map_source: oracle
