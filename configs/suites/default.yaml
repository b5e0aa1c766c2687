# The default suite: the five experiments of Kanazawa, Sato, Morita 2025 (§5.1, from
# paper.yaml: the paper's controller, its dense occlusion-free map `oracle`, belt friction 1.5
# standing for grousers) plus a small Monte Carlo set on rubble and on oblique steps.
# About 2 minutes on 2 cores:
#   crawlbench run configs/suites/default.yaml
kind: suite
name: default
description: "paper experiments (oracle map) and a small Monte Carlo set on rubble and oblique steps"
include: paper.yaml
seed: 2025
limits: {wall_time_s: 300}
statistics: {confidence: 0.95, reliability_confidence: 0.90}

scenarios:
  # Light rubble (15 % cover, pieces 2-8 cm high) with random lateral offsets and headings; a
  # path follower steers back to the course's centre line.
  - name: mc_rubble_light
    terrain: rubble_light
    trials: 10
    start: {y_m: {uniform: [-0.3, 0.3]}, yaw_deg: {uniform: [-10, 10]}}
    command: {type: pure_pursuit, waypoints_m: [[6, 0]], speed_mps: 0.2}
    success: {goal: {x_min_m: 5.5}, time_limit_s: 60}
  # Steps of random height with their edge at a random angle to the approach.
  - name: mc_oblique_step
    terrain:
      type: step
      height_m: {uniform: [0.10, 0.30]}
      yaw_deg: {uniform: [-60, 60]}
      distance_m: 2.0
      length_m: 2.0
    trials: 10
    command: {type: pure_pursuit, waypoints_m: [[8, 0]], speed_mps: 0.2}
    success: {goal: {x_min_m: 6.0}, time_limit_s: 60}
