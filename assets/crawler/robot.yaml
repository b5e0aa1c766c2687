# The paper's crawler (Kanazawa, Sato, Morita 2025): what the URDF cannot say.
#
# Its geometry (crawler.urdf, written by generate_crawler.py; why each dimension):
# - body tracks: pulley axes 0.45 m apart (l_b), pulley radius 0.082 m (r_p), 0.10 m wide
#   either side of a 0.24 m gap, 15 kg each: the paper's Table 1 and its crawler_gazebo robot;
# - flippers: 0.29 m joint axis to tip axis (l_f), 0.06 m wide, radius r_p along their whole
#   length (so Eq. 1's cylinder model of a flipper is exact), 3 kg each, joints at
#   x = +-0.225, y = +-0.23 m: Table 1;
# - belt side edges chamfered 45 deg by 0.012 m: debris beside a belt meets a slope that lifts
#   the belt on to it or slides it aside instead of a square edge that hooks it (on rubble the
#   first slice's flippers caught pieces on their side plates for 5-17 s);
# - chassis between the tracks (5 kg): its bottom 0.01 m above the pulley axes, 0.092 m above
#   flat ground, so what passes under the pulleys passes under the chassis even with the body
#   pitched 4 deg (the first slice's box reached down to 0.034 m and its vertical front snagged
#   on 3 cm debris in 23 of 32 stuck rubble trials; a bottom at 0.068 m still high-centred the
#   baselines on pieces of 7.3-8.2 cm, below the axles); bevelled at 22 deg from x = +-0.15 m up
#   to the ends at x = +-0.25 m, 0.05 m above the axles, so taller debris between the tracks
#   meets a slope the robot rides up, not a wall. Its top stays at 0.09 m above the axles, the
#   LiDAR 0.06 m above it (0.15 m): the sensor sees what it saw before.
kind: robot
urdf: crawler.urdf          # relative to this file

# Belts: a link (and optionally some of its collision elements by name) whose surface is a
# driven belt. axis is the belt's circulation axis in the link frame for a positive (forward)
# belt speed: the belt surface at a contact moves along axis x n_out, n_out the robot's outward
# normal there, so a belt under the robot moves backward and pushes the robot forward.
# Flipper belts run with their side's main belt (the real robot drives them from the same
# sprocket). Rear flipper frames are turned by pi about z, so their axis is -y.
belts:
  - {link: left_track,  side: left,  kind: main,    axis: [0, 1, 0]}
  - {link: right_track, side: right, kind: main,    axis: [0, 1, 0]}
  - {link: flipper_lf,  side: left,  kind: flipper, axis: [0, 1, 0]}
  - {link: flipper_lb,  side: left,  kind: flipper, axis: [0, -1, 0]}
  - {link: flipper_rf,  side: right, kind: flipper, axis: [0, 1, 0]}
  - {link: flipper_rb,  side: right, kind: flipper, axis: [0, -1, 0]}

tread_m: 0.34               # distance between left and right belt centre lines, > 0
belt_speed_limit_mps: 1.0   # |belt speed| cap, > 0
# Belt speeds follow a new command at most this fast, m/s^2, > 0 (a drive motor's acceleration;
# 2 m/s^2 needs 94 N of the ~370 N the belts can pull, so starts do not spin the belts).
belt_acceleration_limit_mps2: 2.0
# Largest force one side's drive pushes its belts with (main and flipper belts together), N, > 0:
# the stall force of its motor at the belt (160 N m at a 0.08 m sprocket). Rigid contacts can
# squeeze a belt jammed between rubble pieces without limit, and the belts then drove with the
# friction of that squeeze (100 kW, and the joints' Baumgarte terms launched the robot; issue 17).
# 2000 N a side is 4.3 times the robot's weight in all: on flat ground friction gives less
# (~690 N at mu 1.5); flippers pressing on a step edge need short pushes above 1200 N (at 1200 N
# the nominal LiDAR oblique-step climb tipped over).
belt_force_limit_N: 2000

# Flipper joints in the order LF, LB, RF, RB. Positive angles raise the tip.
flipper_joints: [lf_joint, lb_joint, rf_joint, rb_joint]
flipper_limit_deg: 70       # symmetric joint limit, overrides the URDF's, in (0, 180]

# Links that carry sensors (contacts on them are labelled "sensor").
sensor_links: [lidar_link]
lidar_link: lidar_link
imu_link: imu_link

# Controller kinematics, paper Table 1 (w_f read as 0.091 m, DESIGN.md).
kinematics:
  l_b_m: 0.45               # body length (pulley axis to pulley axis), > 0
  w_b_m: 0.45               # body width, > 0
  l_f_m: 0.29               # flipper length (joint axis to tip axis), > 0
  w_f_m: 0.091              # flipper width used for map dilation, > 0
  r_p_m: 0.082              # pulley radius, > 0

# Flipper position control: tau = kp e + ki sum(e dt) - kd theta_dot (e = theta* - theta),
# sampled at rate_hz and held, clamped to the URDF effort limit; the integral only runs while
# output is not saturated and |e| < integral_band_rad or the joint stalls (|rate| < 0.1 rad/s);
# the URDF velocity limit is enforced by the motor (an
# implicit velocity constraint, like a gear motor's no-load speed). The URDF limits (100 N m,
# 1.5 rad/s) stand for a 200 W brushless motor (~0.5 N m, 3000 rpm) behind a 1:200 harmonic
# drive: 100 N m peak, 1.5 rad/s (86 deg/s) at the output.
joint_pd:
  rate_hz: 100              # PD sample rate, in (0, 2000]
  kp_Nm_per_rad: 600        # >= 0; ZOH-stable with kd for a free flipper (0.09 kg m^2)
  ki_Nm_per_rad_s: 3000     # >= 0
  kd_Nms_per_rad: 10        # >= 0
  integral_band_rad: 0.05   # > 0
