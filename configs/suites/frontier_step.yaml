# Capability frontiers on a step (issue 21): the step height each controller climbs with 90 %
# reliability, and how that changes with the approach angle. The perturbations are
# paper_robustness.yaml's (speed +-5 %, belt friction 1.4-1.6, start +-2 cm, +-2 deg); the
# height and the edge's yaw are what `crawlbench frontier` searches:
#   crawlbench frontier configs/suites/frontier_step.yaml --scenario kanazawa2025 \
#     --param terrain.height_m
#   crawlbench frontier configs/suites/frontier_step.yaml --scenario kanazawa2025 \
#     --param terrain.height_m --param terrain.yaw_deg --slices 6
# `crawlbench run` on it samples the same ranges at random (10 trials per controller).
kind: suite
name: frontier_step
seed: 21
robot: assets/crawler/robot.yaml
map_source: {type: oracle}
physics: {belt_friction: {uniform: [1.4, 1.6]}}
start: {x_m: {uniform: [-0.02, 0.02]}, y_m: {uniform: [-0.02, 0.02]},
        yaw_deg: {uniform: [-2, 2]}}
# A block 1.5 m deep with its edge at x = 1.2 m, the goal past its far side. A heading-holding
# path follower, as the oblique experiment of paper_robustness.yaml: an oblique edge yaws an
# open-loop robot into it.
terrain: {type: step, height_m: {uniform: [0.05, 0.6]}, distance_m: 1.2, length_m: 2.0,
          yaw_deg: 0}
command: {type: pure_pursuit, waypoints_m: [[5, 0]], speed_mps: {uniform: [0.19, 0.21]}}
success:
  goal: {x_min_m: 4.0}
  time_limit_s: 45         # s; a climb at 0.2 m/s needs about 21-26 s
  tilt_limit_deg: 80       # deg: beyond it the robot has tipped over
  stuck: {distance_m: 0.05, window_s: 8}
scenarios:
  - name: kanazawa2025
    controller: kanazawa2025
    trials: 10
  - name: fixed
    controller: fixed
    trials: 10
  - name: imu_leveling
    controller: imu_leveling
    trials: 10
