# The gate's acceptance suite (tests/app/gate_command_test.cpp): the paper's 0.40 m step
# (configs/suites/paper.yaml) in 8 seeded trials perturbed as configs/suites/paper_robustness.yaml
# perturbs it (speed +-5 %, belt friction 1.4-1.6, start +-2 cm, yaw +-2 deg), with the
# paper's controller. gate_step_040_fixed.yaml runs the same trials (same seeds, same draws)
# with the fixed baseline controller.
kind: suite
name: gate_step_040
seed: 1
robot: assets/crawler/robot.yaml
controller: kanazawa2025
map_source: {type: oracle}
physics: {belt_friction: {uniform: [1.4, 1.6]}}
start: {x_m: {uniform: [-0.02, 0.02]}, y_m: {uniform: [-0.02, 0.02]},
        yaw_deg: {uniform: [-2, 2]}}
success:
  time_limit_s: 40         # s; the climb needs about 21-26 s at 0.2 m/s
  tilt_limit_deg: 80       # deg: beyond it the robot has tipped over
  stuck: {distance_m: 0.05, window_s: 8}
gate:
  confidence: 0.95         # one-sided, of the regression tests against a baseline
  tilt_tolerance_deg: 3    # deg of p95 max tilt allowed above the baseline's
  collision_tolerance: 0.5 # hull collisions per trial allowed above the baseline's
  rules:
    - scenarios: "step_*"
      min_success_rate: 0.75
      max_errors: 0
      max_p95_tilt_deg: 70
scenarios:
  - name: step_040
    terrain: {type: step, height_m: 0.40, distance_m: 1.0, length_m: 1.5}
    command: {type: constant, v_mps: {uniform: [0.19, 0.21]}}
    success: {goal: {x_min_m: 4.0}}
    trials: 8
