# Baseline: posture control from the IMU alone, no map (src/control/baselines.hpp):
# dθ_f/dt = gain·(−σ_f·pitch + λ_f·roll) − leak·(θ_f − nominal), σ_f = ±1 front/rear,
# λ_f = ±1 left/right, tilt taken with a deadband.
kind: controller
type: imu_leveling
gain_per_s: 1.5     # flipper rate per radian of tilt, 1/s, >= 0
leak_per_s: 0.2     # return to nominal, 1/s, >= 0
deadband_deg: 2.0   # tilt ignored below this, deg, in [0, 30]
nominal_deg: 0.0    # rest angle of every flipper, deg, within ±joint_limit_deg
joint_limit_deg: 70 # deg, in (0, 180)
