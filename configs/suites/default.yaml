# The default suite: the five experiments of Kanazawa, Sato, Morita 2025 (§5.1) with the
# paper's controller and its assumption of a dense, occlusion-free map (map source `oracle`),
# plus a small Monte Carlo set on rubble and on oblique steps. About 3 minutes on 2 cores.
#   crawlbench run configs/suites/default.yaml
kind: suite
name: default
description: "paper experiments (oracle map) and a small Monte Carlo set on rubble and oblique steps"
seed: 2025
robot: assets/crawler/robot.yaml
controller: kanazawa2025
map_source: {type: oracle}
limits: {wall_time_s: 300}
success:
  time_limit_s: 60
  tilt_limit_deg: 80
  stuck: {distance_m: 0.05, window_s: 10}
  goal: {x_min_m: 4.5}
statistics: {confidence: 0.95, reliability_confidence: 0.90}

scenarios:
  # §5.1.1: steps of 0.20, 0.30 and 0.40 m (block from x = 1.5 to 3.5), climbed and driven off
  # the far side: the goal lies beyond the block, so the whole robot has left it.
  - name: paper_step_0.20
    terrain: step_0.20
    trials: 1
    command: {type: constant, v_mps: 0.2}
  - name: paper_step_0.30
    terrain: step_0.30
    trials: 1
    command: {type: constant, v_mps: 0.2}
  - name: paper_step_0.40
    terrain: step_0.40
    trials: 1
    command: {type: constant, v_mps: 0.2}
  # §5.1.1: stairs with 0.20 m risers at 45°, up to the top landing (1.6 m high).
  - name: paper_stairs_0.20_45deg
    terrain: stairs_0.20_45deg
    trials: 1
    command: {type: constant, v_mps: 0.2}
    success: {goal: {x_min_m: 3.6, z_min_m: 1.5}}
  # §5.1.2: a 0.30 m step approached at 45°, right side first; a path follower holds the
  # heading (open-loop ω = 0 lets the step yaw the robot into the edge, DESIGN.md).
  - name: paper_oblique_step_0.30_45deg
    terrain: oblique_step_0.30_45deg
    trials: 1
    command: {type: pure_pursuit, waypoints_m: [[8, 0]], speed_mps: 0.2}
    success: {goal: {x_min_m: 6.0}}

  # Monte Carlo: light rubble with random start offsets and headings.
  - name: mc_rubble_light
    terrain: rubble_light
    trials: 10
    start: {y_m: {uniform: [-0.3, 0.3]}, yaw_deg: {uniform: [-10, 10]}}
    command: {type: pure_pursuit, waypoints_m: [[6, 0]], speed_mps: 0.2}
    success: {goal: {x_min_m: 5.5}}
  # Monte Carlo: oblique steps of random height and angle.
  - name: mc_oblique_step
    terrain:
      type: step
      height_m: {uniform: [0.10, 0.30]}
      yaw_deg: {uniform: [-60, 60]}
      distance_m: 2.0
      length_m: 2.0
    trials: 10
    command: {type: pure_pursuit, waypoints_m: [[8, 0]], speed_mps: 0.2}
    success: {goal: {x_min_m: 6.0}}
