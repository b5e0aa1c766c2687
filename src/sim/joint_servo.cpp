#include "sim/joint_servo.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace crawlbench::sim {

JointServo::JointServo(const robot::JointPdConfig& pd, double effort_limit_Nm,
                       double velocity_limit_radps, double sample_period_s)
    : pd_(pd),
      effort_limit_Nm_(effort_limit_Nm),
      velocity_limit_radps_(velocity_limit_radps),
      sample_period_s_(sample_period_s) {}

double JointServo::sample(double target_rad, double q_rad, double qd_radps) {
  const double e = target_rad - q_rad;
  const double pd_tau = pd_.kp_Nm_per_rad * e - pd_.kd_Nms_per_rad * qd_radps;
  if ((std::abs(e) < pd_.integral_band_rad || std::abs(qd_radps) < kStalledRate_radps) &&
      std::abs(pd_tau + integral_torque_Nm_) < effort_limit_Nm_) {
    integral_torque_Nm_ += pd_.ki_Nm_per_rad_s * e * sample_period_s_;
    integral_torque_Nm_ = std::clamp(integral_torque_Nm_, -effort_limit_Nm_, effort_limit_Nm_);
  }
  held_torque_Nm_ = std::clamp(pd_tau + integral_torque_Nm_, -effort_limit_Nm_, effort_limit_Nm_);
  return held_torque_Nm_;
}

JointServo::MotorCommand JointServo::motor(double dt_s) const {
  // Below a nano-newton-metre the motor is off rather than holding the speed limit with nothing.
  constexpr double kNoTorque_Nm = 1e-9;
  const double tau = held_torque_Nm_;
  if (std::abs(tau) < kNoTorque_Nm) return {};
  return {true, tau > 0 ? velocity_limit_radps_ : -velocity_limit_radps_, std::abs(tau) * dt_s};
}

int joint_pd_period_steps(double rate_hz, double dt_s) {
  const double steps = 1.0 / (rate_hz * dt_s);
  const double whole = std::round(steps);
  if (whole >= 1.0 && std::abs(steps - whole) <= 1e-6 * steps) return static_cast<int>(whole);
  const double physics_hz = 1.0 / dt_s;
  std::ostringstream message;
  message << "robot.yaml joint_pd.rate_hz " << rate_hz << " Hz is not the physics rate ("
          << physics_hz << " Hz, 1 / dt_s) over a whole number of steps";
  if (steps >= 1.0) {
    message << "; it would run at " << physics_hz / std::max(1.0, whole)
            << " Hz; nearest: " << physics_hz / std::floor(steps) << " or "
            << physics_hz / std::ceil(steps) << " Hz";
  } else {
    message << "; it is faster than the physics, at most " << physics_hz << " Hz";
  }
  throw core::InputError(message.str());
}

}  // namespace crawlbench::sim
