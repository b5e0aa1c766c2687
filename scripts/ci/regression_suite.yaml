# Example suite of a controller repository (copy it to suites/regression.yaml there): the
# paper's five experiments (crawlbench's configs/suites/paper.yaml, installed with it) in
# seeded, perturbed trials, run with the repository's controller, and the gate's rules.
# The gate compares each run with a baseline on the same seeds (paired, McNemar), so keep
# `seed`, the scenario names and their distributions fixed; change them only together with
# a new baseline. ~1.5-2.5 s of CPU per trial: 5 x 8 trials take ~1.5 min on 2 cores.
kind: suite
name: regression
seed: 1
robot: assets/crawler/robot.yaml     # crawlbench's crawler (found in its installed data)
# ADAPT: your controller. A registered controller with your parameters, e.g.
#   controller: {type: kanazawa2025, ...}
# (see `crawlbench list`, and src/control/README.md for the parameters).
controller: kanazawa2025
map_source: {type: oracle}
physics: {belt_friction: {uniform: [1.4, 1.6]}}
start: {x_m: {uniform: [-0.02, 0.02]}, y_m: {uniform: [-0.02, 0.02]},
        yaw_deg: {uniform: [-2, 2]}}
success:
  time_limit_s: 40
  tilt_limit_deg: 80
  stuck: {distance_m: 0.05, window_s: 8}
gate:
  confidence: 0.95           # one-sided, of the regression tests against the baseline
  tilt_tolerance_deg: 3      # p95 max tilt may rise this much above the baseline's (deg)
  collision_tolerance: 0.25  # hull collisions per trial may rise this much
  rules:
    - scenarios: "*"
      max_errors: 0
    - scenarios: "step_*"
      min_success_rate: 0.75
      max_p95_tilt_deg: 60
    - scenarios: stairs
      min_success_rate: 0.5
scenarios:
  - name: step_020
    terrain: {type: step, height_m: 0.20, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: {uniform: [0.19, 0.21]}}
    success: {goal: {x_min_m: 4.0}}
    trials: 8
  - name: step_030
    terrain: {type: step, height_m: 0.30, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: {uniform: [0.19, 0.21]}}
    success: {goal: {x_min_m: 4.0}}
    trials: 8
  - name: step_040
    terrain: {type: step, height_m: 0.40, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: {uniform: [0.19, 0.21]}}
    success: {goal: {x_min_m: 4.0}}
    trials: 8
  - name: stairs
    terrain: {type: stairs, riser_m: 0.20, inclination_deg: 45, count: 5, distance_m: 1.0,
              landing_m: 2.0}
    command: {type: constant, v_mps: {uniform: [0.19, 0.21]}}
    success: {goal: {x_min_m: 3.5}}
    trials: 8
  - name: oblique
    terrain: {type: step, height_m: 0.30, distance_m: 1.2, yaw_deg: -45, length_m: 2.0}
    command: {type: pure_pursuit, waypoints_m: [[5, 0]], speed_mps: {uniform: [0.19, 0.21]}}
    success: {goal: {x_min_m: 4.0}}
    trials: 8
