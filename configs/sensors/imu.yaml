# A MEMS IMU with an attitude filter: roll and pitch of the robot frame R and body rates.
# Keys in src/sensors/imu.hpp; degrees in keys ending in _deg or _deg_s.
kind: imu
angle_noise_stddev_deg: 0.1     # white noise on roll and pitch
rate_noise_stddev_deg_s: 0.2    # white noise on each body rate
roll_bias_deg: 0.0
pitch_bias_deg: 0.0
rate_bias_deg_s: [0.0, 0.0, 0.0]
angle_bias_stddev_deg: 0.2      # per-trial random offset (mounting error)
rate_bias_stddev_deg_s: 0.1
