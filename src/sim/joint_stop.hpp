#pragma once
/// A revolute joint's end stops as a constraint of their own, apart from the joint's motor.
///
/// Bullet's btHingeConstraint limit, as sim::World used it, is soft and elastic: its
/// correction is scaled by a bias factor (0.3) and its relaxation factor reflects the approach
/// speed, so a 10 rad/s swing goes 0.01 rad past the stop and rebounds at 1.8 rad/s
/// (tests/sim/joint_stop_test.cpp), and a flipper pressed by rubble sat 7 deg past its stop.
/// It also shares one solver row with the motor, whose +-effort bound that row drops while the
/// limit is active. JointStop is one row of its own, so the motor's row always keeps its bound.
///
/// The stop is inelastic and speculative: within kActivationMarginRad of a limit it adds one
/// angular row that lets the joint approach the stop exactly up to the limit in this step, and
/// drives a violation (left by an unconverged solve) back at erp / dt, like the hinge's other
/// rows. Its torque is the structure's, not the actuator's: joint feedback (and so the audit's
/// actuator work) leaves it out.

#include <BulletDynamics/ConstraintSolver/btHingeConstraint.h>
#include <BulletDynamics/ConstraintSolver/btTypedConstraint.h>

namespace crawlbench::sim {

class JointStop : public btTypedConstraint {
 public:
  /// `hinge` gives the axis and the angle; `sign` maps its angle to the joint angle q
  /// (q = sign * getHingeAngle()); q stays in [lower_rad, upper_rad].
  JointStop(btHingeConstraint& hinge, double sign, double lower_rad, double upper_rad);

  /// The joint torque the stop applied in the last step, N m (positive increases q).
  double last_torque_Nm(double dt_s) const;

  void getInfo1(btConstraintInfo1* info) override;
  void getInfo2(btConstraintInfo2* info) override;
  void setParam(int num, btScalar value, int axis) override;
  btScalar getParam(int num, int axis) const override;

  /// Distance from a limit (rad) within which the stop's row is in the solve, > 0.
  static constexpr double kActivationMarginRad = 0.05;

 private:
  btHingeConstraint& hinge_;
  double sign_;
  double lower_rad_;
  double upper_rad_;
  int active_ = 0;  ///< +1: lower stop, -1: upper stop, 0: none in this step
  double q_ = 0;    ///< joint angle at getInfo1
};

}  // namespace crawlbench::sim
