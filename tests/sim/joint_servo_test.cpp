// The flipper servo on hand-made joint states: the PD law, the effort limit, when the
// integrator runs and when it must not, the motor command, and the PD rates a physics step
// allows.
#include "sim/joint_servo.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"

namespace crawlbench::sim {
namespace {

robot::JointPdConfig gains(double kp, double ki, double kd, double band = 0.05) {
  robot::JointPdConfig pd;
  pd.kp_Nm_per_rad = kp;
  pd.ki_Nm_per_rad_s = ki;
  pd.kd_Nms_per_rad = kd;
  pd.integral_band_rad = band;
  return pd;
}

TEST(JointServo, IsAPdOnTheErrorAndTheJointRate) {
  JointServo servo(gains(600, 0, 10), 50.0, 2.0, 0.01);
  // e = 0.3 - 0.28 = 0.02 rad, qd = 0.5 rad/s: 600 * 0.02 - 10 * 0.5 = 7 N m.
  EXPECT_NEAR(servo.sample(0.3, 0.28, 0.5), 7.0, 1e-12);
  EXPECT_NEAR(servo.held_torque_Nm(), 7.0, 1e-12);
  // Moving away from the target adds to it.
  EXPECT_NEAR(servo.sample(0.3, 0.28, -0.5), 17.0, 1e-12);
}

TEST(JointServo, NeverExceedsTheJointEffort) {
  JointServo servo(gains(600, 3000, 10), 50.0, 2.0, 0.01);
  EXPECT_EQ(servo.sample(1.0, 0.0, 0.0), 50.0);  // 600 N m asked
  EXPECT_EQ(servo.sample(-1.0, 0.0, 0.0), -50.0);
  EXPECT_EQ(servo.integral_torque_Nm(), 0.0);  // saturated: the integrator did not wind up
}

TEST(JointServo, IntegratesNearTheTargetOrWhenStalledAndNotWhileMovingToAFarOne) {
  // Near the target (|e| = 0.01 < 0.05): ki * e * period = 3000 * 0.01 * 0.01 = 0.3 N m a sample.
  JointServo near(gains(600, 3000, 10), 50.0, 2.0, 0.01);
  near.sample(0.31, 0.30, 0.2);
  EXPECT_NEAR(near.integral_torque_Nm(), 0.3, 1e-12);
  near.sample(0.31, 0.30, 0.2);
  EXPECT_NEAR(near.integral_torque_Nm(), 0.6, 1e-12);
  EXPECT_NEAR(near.held_torque_Nm(), 600 * 0.01 - 10 * 0.2 + 0.6, 1e-12);
  // Far (e = 0.06) but stalled (|qd| = 0.05 < 0.1 rad/s): a load holds it short of the target.
  JointServo stalled(gains(600, 3000, 10), 50.0, 2.0, 0.01);
  stalled.sample(0.36, 0.30, 0.05);
  EXPECT_NEAR(stalled.integral_torque_Nm(), 3000 * 0.06 * 0.01, 1e-12);
  // Far and moving toward it: no integration (it would overshoot).
  JointServo moving(gains(600, 3000, 10), 50.0, 2.0, 0.01);
  moving.sample(0.36, 0.30, 0.5);
  EXPECT_EQ(moving.integral_torque_Nm(), 0.0);
  EXPECT_NEAR(moving.held_torque_Nm(), 600 * 0.06 - 10 * 0.5, 1e-12);
}

TEST(JointServo, HoldsItsTorqueBetweenSamplesAndCommandsTheSpeedLimitWithIt) {
  JointServo servo(gains(600, 0, 10), 50.0, 2.0, 0.01);
  EXPECT_FALSE(servo.motor(0.001).enabled);  // nothing sampled yet: no torque, motor off
  servo.sample(0.3, 0.28, 0.5);              // 7 N m
  const JointServo::MotorCommand up = servo.motor(0.001);
  EXPECT_TRUE(up.enabled);
  EXPECT_EQ(up.velocity_radps, 2.0);
  EXPECT_NEAR(up.max_impulse_Nms, 7.0 * 0.001, 1e-15);
  servo.sample(0.26, 0.28, 0.5);  // 600 * -0.02 - 5 = -17 N m
  const JointServo::MotorCommand down = servo.motor(0.002);
  EXPECT_EQ(down.velocity_radps, -2.0);
  EXPECT_NEAR(down.max_impulse_Nms, 17.0 * 0.002, 1e-15);
  servo.sample(0.28, 0.28, 0.0);  // on target, at rest: no torque
  EXPECT_FALSE(servo.motor(0.001).enabled);
}

TEST(JointServo, SamplesAtAWholeNumberOfPhysicsSteps) {
  EXPECT_EQ(joint_pd_period_steps(1000.0, 0.001), 1);
  EXPECT_EQ(joint_pd_period_steps(100.0, 0.001), 10);
  EXPECT_EQ(joint_pd_period_steps(250.0, 0.002), 2);
  try {
    joint_pd_period_steps(300.0, 0.001);  // 3.33 steps: it would run at 333 Hz
    ADD_FAILURE() << "300 Hz at 1 kHz physics was accepted";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("would run at 333.333 Hz"), std::string::npos) << m;
    EXPECT_NE(m.find("nearest: 333.333 or 250 Hz"), std::string::npos) << m;
  }
  EXPECT_THROW(joint_pd_period_steps(2000.0, 0.001), core::InputError);  // faster than physics
}

}  // namespace
}  // namespace crawlbench::sim
