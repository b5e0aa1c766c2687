# The rubble study (issue 17): light, medium and heavy rubble and medium rubble of light, loose
# debris (terrains/rubble_*.yaml), each with the paper's controller and two baselines, 50
# seeded, perturbed trials per cell (600 in all). Every piece lies in a stable pose; pieces of
# 10 kg or less are loose rigid bodies (concrete, 2400 kg/m^3; wood, 600, in rubble_loose).
# Oracle map (the paper's assumption): what it measures is the controller on the terrain, not
# perception. About 20 minutes on 2 cores:
#   crawlbench run configs/suites/rubble.yaml
kind: suite
name: rubble
seed: 17
description: "rubble study: light, medium, heavy, loose x kanazawa2025, fixed, imu_leveling"
robot: assets/crawler/robot.yaml
map_source: {type: oracle}
# Belt friction 1.4-1.6 as in the paper suites (the grousers of the paper's robot).
physics: {belt_friction: {uniform: [1.4, 1.6]}}
# Anywhere across the middle of the 3 m wide field, heading +-10 deg; a path follower steers
# back to the centre line and holds the heading.
start: {y_m: {uniform: [-0.3, 0.3]}, yaw_deg: {uniform: [-10, 10]}}
command: {type: pure_pursuit, waypoints_m: [[7, 0]], speed_mps: {uniform: [0.19, 0.21]}}
# The field spans x 1-5 m; the goal is past it. 60 s is twice the time at 0.2 m/s.
success:
  goal: {x_min_m: 5.5}
  time_limit_s: 60
  tilt_limit_deg: 80
  stuck: {distance_m: 0.05, window_s: 10}
# Each scenario: 3 controllers (grid) x 50 repetitions.
scenarios:
  - name: light
    terrain: rubble_light
    controller: {grid: [kanazawa2025, fixed, imu_leveling]}
    trials: 50
  - name: medium
    terrain: rubble_medium
    controller: {grid: [kanazawa2025, fixed, imu_leveling]}
    trials: 50
  - name: heavy
    terrain: rubble_heavy
    controller: {grid: [kanazawa2025, fixed, imu_leveling]}
    trials: 50
  - name: loose
    terrain: rubble_loose
    controller: {grid: [kanazawa2025, fixed, imu_leveling]}
    trials: 50
