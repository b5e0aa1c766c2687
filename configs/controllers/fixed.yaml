# Baseline: the flippers held at constant angles (src/control/baselines.hpp).
kind: controller
type: fixed
angles_deg: [0.0, 0.0, 0.0, 0.0]  # LF, LB, RF, RB joint angles, tip up positive, deg, each in ±joint_limit_deg
joint_limit_deg: 70               # deg, in (0, 180)
