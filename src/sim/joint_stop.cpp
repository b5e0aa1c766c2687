#include "sim/joint_stop.hpp"

#include <limits>

namespace crawlbench::sim {

JointStop::JointStop(btHingeConstraint& hinge, double sign, double lower_rad, double upper_rad)
    // No Bullet type of its own: MAX_CONSTRAINT_TYPE only keeps the debug drawer away.
    : btTypedConstraint(MAX_CONSTRAINT_TYPE, hinge.getRigidBodyA(), hinge.getRigidBodyB()),
      hinge_(hinge),
      sign_(sign),
      lower_rad_(lower_rad),
      upper_rad_(upper_rad) {}

void JointStop::getInfo1(btConstraintInfo1* info) {
  q_ = sign_ *
       hinge_.getHingeAngle(m_rbA.getCenterOfMassTransform(), m_rbB.getCenterOfMassTransform());
  active_ = 0;
  if (q_ < lower_rad_ + kActivationMarginRad) {
    active_ = 1;
  } else if (q_ > upper_rad_ - kActivationMarginRad) {
    active_ = -1;
  }
  info->m_numConstraintRows = active_ != 0 ? 1 : 0;
  info->nub = 0;
}

void JointStop::getInfo2(btConstraintInfo2* info) {
  if (active_ == 0) return;
  // getHingeAngle() grows at axis . (w_A - w_B), axis = the hinge's z in A, in W, so the row's
  // velocity is dq/dt = sign * axis . (w_A - w_B).
  const btVector3 axis_W = sign_ * (m_rbA.getCenterOfMassTransform().getBasis() *
                                    hinge_.getAFrame().getBasis().getColumn(2));
  for (int i = 0; i < 3; ++i) {
    info->m_J1angularAxis[i] = axis_W[i];
    info->m_J2angularAxis[i] = -axis_W[i];
  }
  const double limit = active_ > 0 ? lower_rad_ : upper_rad_;
  const double gap = limit - q_;  // > 0 at the lower stop or < 0 at the upper one: violated
  const bool violated = active_ > 0 ? gap > 0 : gap < 0;
  // Free motion up to the stop in one step; a violation is corrected at erp / dt.
  info->m_constraintError[0] = (violated ? info->erp : 1.0) * info->fps * gap;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  info->m_lowerLimit[0] = active_ > 0 ? 0.0 : -kInf;
  info->m_upperLimit[0] = active_ > 0 ? kInf : 0.0;
}

double JointStop::last_torque_Nm(double dt_s) const {
  return active_ != 0 ? getAppliedImpulse() / dt_s : 0.0;
}

void JointStop::setParam(int, btScalar, int) {}

btScalar JointStop::getParam(int, int) const { return 0; }

}  // namespace crawlbench::sim
