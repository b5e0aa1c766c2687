# The five experiments of Kanazawa, Sato, Morita 2025 (Section 5.1): steps of 0.20, 0.30 and
# 0.40 m, stairs of 0.20 m risers at 45 deg, and a 0.30 m step approached at 45 deg, at the
# paper's 0.2 m/s, with the paper's controller and the oracle map (the paper's dense,
# occlusion-free cloud). tests/runner/paper_experiments_test.cpp runs it and checks what the
# paper reports; configs/suites/paper_lidar.yaml runs the same with the accumulated LiDAR map.
kind: suite
name: paper
seed: 1
description: Kanazawa et al. 2025, Section 5.1, closed loop
robot: assets/crawler/robot.yaml
controller: kanazawa2025
map_source: {type: oracle}
# Belt-terrain friction 1.5, not the smooth-belt 0.8 of the physics default: a belt lying on
# a 45 deg flight must hold tan 45 = 1 at least, and in closed loop the body pitches to
# 48-57 deg on the nosings (tan 50 = 1.19). Measured (seed 1): the stairs slide back at
# mu = 0.8 and 1.0 (x = 1.16 m, pitch 47-55 deg); at 1.2 they are climbed but stall 3.5 s
# below the top and the driving pitch dips to 35 deg; at 1.5 they are climbed without the
# long stall. The paper's Gazebo robot had grousers, which catch the nosings; mu = 1.5
# stands for them on every terrain alike (rubber on concrete is about 0.8-1.0, grousers add
# interlock). At mu = 0.8 the controller's default search_min_length_m (0.12 m) leaves the
# 0.30 m, 0.40 m and oblique steps stuck; see src/control/kanazawa_params.hpp.
physics: {belt_friction: 1.5}
success:
  time_limit_s: 40         # s; each experiment needs about 21-26 s at 0.2 m/s
  tilt_limit_deg: 80       # deg: beyond it the robot has tipped over
  stuck: {distance_m: 0.05, window_s: 8}
scenarios:
  # Each step is a block 1.5 m deep (the whole 0.61 m robot stands on it), edge at x = 1 m;
  # the goal at x = 4 m is past its far edge (x = 2.5 m), so the robot climbs up, drives
  # across and comes down the far side.
  - name: step_020
    terrain: {type: step, height_m: 0.20, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: 0.2}
    success: {goal: {x_min_m: 4.0}}
    trials: 1
  - name: step_030
    terrain: {type: step, height_m: 0.30, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: 0.2}
    success: {goal: {x_min_m: 4.0}}
    trials: 1
  - name: step_040
    terrain: {type: step, height_m: 0.40, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: 0.2}
    success: {goal: {x_min_m: 4.0}}
    trials: 1
  # Five 0.20 m risers at 45 deg (0.20 m treads) from x = 1 m to a 2 m landing at z = 1 m;
  # the goal x = 3.5 m is on the landing, the whole robot past the top nosing (x = 1.8 m).
  # Steered along y = 0 by the path follower, as an operator would: under a constant command
  # the robot, pitched 45 deg on the flight, sometimes yaws and wedges across it with a
  # flipper on a riser (2 of 1000 perturbed trials in paper_robustness.yaml at 1/500 s, 0 at
  # 1/200 s); steered, 0 of 1000 at both rates (src/sim/README.md).
  - name: stairs
    terrain: {type: stairs, riser_m: 0.20, inclination_deg: 45, count: 5, distance_m: 1.0,
              landing_m: 2.0}
    command: {type: pure_pursuit, waypoints_m: [[5, 0]], speed_mps: 0.2}
    success: {goal: {x_min_m: 3.5}}
    trials: 1
  # The 0.30 m step with its edge turned -45 deg about z, so the right side meets it first
  # (the paper's Fig. 11). A heading-holding path follower (the paper allows one): with
  # omega = 0 open loop the oblique edge yaws the robot into it (DESIGN.md).
  - name: oblique
    terrain: {type: step, height_m: 0.30, distance_m: 1.2, yaw_deg: -45, length_m: 2.0}
    command: {type: pure_pursuit, waypoints_m: [[5, 0]], speed_mps: 0.2}
    success: {goal: {x_min_m: 4.0}}
    # Which flipper lifts first on the ascent (Fig. 11: RF, then LF): rises above 10 deg
    # count while the centre is before x = 1.65 m, where the left rear joint (0.225 m behind
    # and beside it) reaches the edge x = 1.2 m + y; later ones belong to the far side.
    metrics: {flipper_rise_deg: 10, flipper_rise_region: {x_max_m: 1.65}}
    trials: 1
