// JointStop on a one-link pendulum: a 10 kg, 1 m arm hinged to the static world, gravity pulling
// it into one of its end stops with 49 N m.
#include "sim/joint_stop.hpp"

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace crawlbench::sim {
namespace {

constexpr double kDt = 0.001;
constexpr double kLimit = 0.3;                         // rad, both ways
constexpr double kMass = 10.0;                         // kg
constexpr double kGravityTorque = kMass * 9.81 * 0.5;  // N m about the pivot, arm horizontal

/// How the pendulum's end stops are modelled.
enum class Stops { kJointStop, kBulletHingeLimit };

struct Pendulum {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  btBoxShape arm_shape{btVector3(0.5, 0.05, 0.05)};
  std::unique_ptr<btRigidBody> base;
  std::unique_ptr<btRigidBody> arm;
  std::unique_ptr<btHingeConstraint> hinge;
  std::unique_ptr<JointStop> stop;

  explicit Pendulum(Stops stops) {
    world.setGravity(btVector3(0, 0, -9.81));
    world.getSolverInfo().m_numIterations = 50;
    base = std::make_unique<btRigidBody>(0.0, nullptr, nullptr);
    btVector3 inertia;
    arm_shape.calculateLocalInertia(kMass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(kMass, nullptr, &arm_shape, inertia);
    info.m_startWorldTransform.setOrigin(btVector3(0.5, 0, 0));  // the arm points along +x
    arm = std::make_unique<btRigidBody>(info);
    arm->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(base.get());
    world.addRigidBody(arm.get());
    // Hinge about y through the origin; gravity turns the arm toward -z.
    hinge =
        std::make_unique<btHingeConstraint>(*base, *arm, btVector3(0, 0, 0), btVector3(-0.5, 0, 0),
                                            btVector3(0, 1, 0), btVector3(0, 1, 0));
    if (stops == Stops::kBulletHingeLimit) {
      hinge->setLimit(-kLimit, kLimit, 0.9, 0.3, 1.0);  // how sim::World used to set them
    } else {
      stop = std::make_unique<JointStop>(*hinge, 1.0, -kLimit, kLimit);
    }
    world.addConstraint(hinge.get(), true);
    if (stop) world.addConstraint(stop.get(), true);
  }
  ~Pendulum() {
    if (stop) world.removeConstraint(stop.get());
    world.removeConstraint(hinge.get());
    world.removeRigidBody(arm.get());
    world.removeRigidBody(base.get());
  }
  double angle() { return hinge->getHingeAngle(); }
  void run(double seconds) {
    for (int i = 0; i < std::lround(seconds / kDt); ++i) world.stepSimulation(kDt, 0, kDt);
  }
  /// Lets gravity lay the arm on its stop; returns the side (+1 or -1, hinge angle's sign).
  double settle_on_stop() {
    run(1.5);
    return angle() > 0 ? 1.0 : -1.0;
  }
  /// A motor of at most `torque_Nm` driving the arm off its stop at 1.5 rad/s.
  void drive_off_stop(double side, double torque_Nm) {
    hinge->enableAngularMotor(true, -side * 1.5, torque_Nm * kDt);
  }
};

TEST(JointStop, HoldsTheArmAtTheLimitAtRest) {
  Pendulum p(Stops::kJointStop);
  const double side = p.settle_on_stop();
  EXPECT_NEAR(std::abs(p.angle()), kLimit, 1e-3);
  EXPECT_LT(p.arm->getAngularVelocity().length(), 1e-3);
  EXPECT_NEAR(p.stop->last_torque_Nm(kDt), -side * kGravityTorque * std::cos(kLimit),
              0.02 * kGravityTorque)
      << "the stop carries the arm's weight";
}

TEST(JointStop, AFastSwingStopsAtTheLimitWithoutRebound) {
  Pendulum p(Stops::kJointStop);
  p.world.setGravity(btVector3(0, 0, 0));
  p.arm->setAngularVelocity(btVector3(0, 10.0, 0));  // 10 rad/s toward one stop
  p.arm->setLinearVelocity(btVector3(0, 0, -5.0));
  double max_excess = 0;
  for (int i = 0; i < 300; ++i) {
    p.run(kDt);
    max_excess = std::max(max_excess, std::abs(p.angle()) - kLimit);
  }
  EXPECT_LT(max_excess, 1e-3) << "speculative: the swing ends at the limit, not past it";
  EXPECT_LT(p.arm->getAngularVelocity().length(), 0.05) << "inelastic: no rebound";
}

TEST(JointStop, AMotorWeakerThanTheLoadCannotLiftTheArmOffItsStop) {
  Pendulum p(Stops::kJointStop);
  const double side = p.settle_on_stop();
  p.drive_off_stop(side, 0.5 * kGravityTorque);
  p.run(1.0);
  EXPECT_NEAR(std::abs(p.angle()), kLimit, 1e-3) << "the motor has half the torque needed";
}

TEST(JointStop, AMotorStrongerThanTheLoadLiftsTheArmOffItsStop) {
  Pendulum p(Stops::kJointStop);
  const double side = p.settle_on_stop();
  p.drive_off_stop(side, 2.0 * kGravityTorque);
  p.run(0.2);
  EXPECT_LT(std::abs(p.angle()), kLimit - 0.1);
}

// Why JointStop replaces Bullet's hinge limit (as sim::World set it): that limit is soft (its
// correction scaled by 0.3) and elastic (relaxation 1 reflects the approach speed), so the same
// swing goes past the stop and rebounds.
TEST(JointStop, BulletsOwnHingeLimitOvershootsAndRebounds) {
  Pendulum p(Stops::kBulletHingeLimit);
  p.world.setGravity(btVector3(0, 0, 0));
  p.arm->setAngularVelocity(btVector3(0, 10.0, 0));
  p.arm->setLinearVelocity(btVector3(0, 0, -5.0));
  double max_excess = 0;
  for (int i = 0; i < 300; ++i) {
    p.run(kDt);
    max_excess = std::max(max_excess, std::abs(p.angle()) - kLimit);
  }
  std::printf("Bullet hinge limit: overshoot %.4f rad, rate after %.3f rad/s\n", max_excess,
              p.arm->getAngularVelocity().length());
  EXPECT_GT(max_excess, 5e-3);
  EXPECT_GT(p.arm->getAngularVelocity().length(), 0.5);
}

}  // namespace
}  // namespace crawlbench::sim
