#pragma once
/// A flipper's servo, as robot.yaml's `joint_pd` describes it: a PD controller with a
/// conditional integrator, sampled at joint_pd.rate_hz with its torque held between samples and
/// limited to the joint's effort, driving a gear motor that pushes toward the joint's speed
/// limit with at most that torque. In the joint's own convention (a positive angle raises the
/// tip); World turns the motor command into Bullet's hinge convention.

#include "robot/robot_config.hpp"

namespace crawlbench::sim {

/// What a URDF joint without an effort limit (0) may apply, N m: unlimited in practice.
inline constexpr double kUnlimitedEffort_Nm = 1e6;
/// What a URDF joint without a velocity limit (0) may turn at, rad/s: unlimited in practice.
inline constexpr double kUnlimitedVelocity_radps = 100.0;

class JointServo {
 public:
  /// What the hinge's motor gets for one physics step.
  struct MotorCommand {
    bool enabled = false;          ///< false: no torque, the motor is off
    double velocity_radps = 0.0;   ///< the speed limit, in the direction of the held torque
    double max_impulse_Nms = 0.0;  ///< |held torque| × dt: the most the motor may apply
  };

  JointServo() = default;
  /// `effort_limit_Nm` and `velocity_limit_radps` are the joint's (> 0; see the constants above
  /// for URDF joints that give none), `sample_period_s` the time between PD samples.
  JointServo(const robot::JointPdConfig& pd, double effort_limit_Nm, double velocity_limit_radps,
             double sample_period_s);

  /// One PD sample at joint angle `q_rad` and rate `qd_radps` toward `target_rad`. The
  /// integrator runs near the target (|e| < integral_band_rad) or when the joint stalls short
  /// of it under load (|qd| < kStalledRate_radps); never while the output saturates, nor while
  /// the joint moves toward a far target (that would overshoot). Returns the held torque.
  double sample(double target_rad, double q_rad, double qd_radps);

  /// The torque held until the next sample, N m, within ± the effort limit.
  double held_torque_Nm() const { return held_torque_Nm_; }
  /// The integrator's share of it, N m (ki × Σ e dt, within ± the effort limit).
  double integral_torque_Nm() const { return integral_torque_Nm_; }

  /// The motor command for a physics step of `dt_s`: below the speed limit the motor applies
  /// exactly the held torque, at the limit only what holds the speed (a gear motor's no-load
  /// speed), solved implicitly by Bullet so that stiff gains stay stable.
  MotorCommand motor(double dt_s) const;

  /// Below this joint rate a joint short of its target counts as stalled, rad/s.
  static constexpr double kStalledRate_radps = 0.1;

 private:
  robot::JointPdConfig pd_;
  double effort_limit_Nm_ = kUnlimitedEffort_Nm;
  double velocity_limit_radps_ = kUnlimitedVelocity_radps;
  double sample_period_s_ = 0.0;
  double held_torque_Nm_ = 0.0;
  double integral_torque_Nm_ = 0.0;
};

/// Physics steps per PD sample: the PD samples every k-th step, so its rate must be the physics
/// rate over a whole k (another would run at a rate the robot file does not say). Throws
/// core::InputError naming the rates it could run at instead.
int joint_pd_period_steps(double rate_hz, double dt_s);

}  // namespace crawlbench::sim
