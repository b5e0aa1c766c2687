#pragma once
/// The robot as Bullet bodies: the links joined by fixed joints become one rigid body (a
/// compound of their collision shapes, with the group's mass, centre of mass and principal
/// inertia), every other joint a hinge with its end stops and, for a flipper, its servo. Built
/// from the model once per trial and added to the dynamics world; destroyed, it takes them out
/// again (so it must not outlive the world). Inside sim only.

#include <btBulletDynamicsCommon.h>

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "core/frames.hpp"
#include "core/robot_part.hpp"
#include "robot/robot_model.hpp"
#include "sim/belt_seams.hpp"
#include "sim/joint_servo.hpp"
#include "sim/joint_stop.hpp"

namespace crawlbench::sim {

using core::RobotPart;

/// One child shape of a robot body's compound: where it came from and what it is.
struct ChildInfo {
  int link = -1;
  std::optional<int> flipper;  // 0..3 if the link belongs to a flipper body
  std::optional<size_t> belt;  // index into RobotModel::belts if the shape is a belt's
  bool main_belt = false;
  bool sensor = false;
  btVector3 axis_P{0, 1, 0};  // belt circulation axis in the body frame P
  int side = 0;               // 0 left, 1 right
  /// A belt piece's seams with the belt's other pieces, faces in the body frame P (empty
  /// `seams` for a belt of one piece and for other shapes).
  BeltPieceSeams seams;
};

/// One rigid body of the robot: a set of links joined by fixed joints.
struct BodyInfo {
  int root_link = -1;
  core::Pose X_GP = core::Pose::Identity();  // principal (Bullet body) frame P in group frame G
  std::vector<ChildInfo> children;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btRigidBody> body;
};

struct HingeInfo {
  int joint = -1;
  int body_a = -1;
  int body_b = -1;
  std::unique_ptr<btHingeConstraint> hinge;
  std::unique_ptr<JointStop> stop;  // the end stops of a revolute joint (after `hinge`)
  btJointFeedback feedback;
  double lower = 0, upper = 0;
  bool limited = false;
  JointServo servo;        // a flipper's; the other joints' stay unused
  double last_rate = 0.0;  // joint rate after the last step, rad/s (for its work)
};

/// The part of the robot a contact on `child` touches, from the outward normal of the robot
/// there (`n_out_W`) and, for a belt, its circulation axis (`axis_W`, both in W): a belt's
/// running surface is its belt, its rims the hull (main belts) or the flipper's side plate; a
/// sensor link is the sensor, a flipper's other shapes its side plate, the rest the hull.
RobotPart contact_part(const ChildInfo& child, const core::Vec3& axis_W, const core::Vec3& n_out_W);

struct RobotBodies {
  /// Builds the bodies at X_WR with the flipper joints at `q0` (LF, LB, RF, RB) and adds them
  /// and the hinges to `world`. `servo_period_s`: the time between the flipper servos' PD
  /// samples. Throws core::InputError for a prismatic joint or a root body without mass
  /// (before anything is added to the world).
  RobotBodies(const robot::RobotModel& model, const core::Pose& X_WR,
              const std::array<double, 4>& q0, double collision_margin_m, double servo_period_s,
              btDynamicsWorld& world);
  ~RobotBodies();
  RobotBodies(const RobotBodies&) = delete;
  RobotBodies& operator=(const RobotBodies&) = delete;

  /// Bullet's hinge angle reads opposite to the URDF joint angle for our frame choice: with
  /// useReferenceFrameA = false, getHingeAngle() = atan2(yB . xA, yB . yA) = -q when B is turned
  /// by +q about A's z, and a positive motor velocity increases getHingeAngle() (DESIGN.md warns
  /// of this; tests/sim/world_test.cpp pins it through link poses).
  static constexpr double kHingeSign = -1.0;
  /// A joint's angle in the URDF's convention, rad.
  double hinge_angle(const HingeInfo& h) const { return kHingeSign * h.hinge->getHingeAngle(); }

  /// What a link without mass that moves (a child of a hinge) gets instead: the solver would be
  /// singular with none.
  static constexpr double kMasslessLinkMass_kg = 1e-3;
  static constexpr double kMasslessLinkInertia_kgm2 = 1e-7;
  /// The smallest principal moment a body gets, kg m^2 (a thin rod's would be 0).
  static constexpr double kMinPrincipalInertia_kgm2 = 1e-9;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // children of the compounds
  std::vector<BodyInfo> bodies;                           // 0 holds the root link
  std::vector<int> body_of_link;
  std::vector<core::Pose> X_PL;  // link frame in its body's P frame
  std::vector<HingeInfo> hinges;
  std::vector<std::optional<size_t>> hinge_of_joint;   // none for fixed joints
  std::array<std::optional<size_t>, 4> flipper_hinge;  // LF, LB, RF, RB; none if it has none
  /// Flipper f's hinge, or null when the robot has no such flipper.
  HingeInfo* flipper(int f) { return flipper_hinge[f] ? &hinges[*flipper_hinge[f]] : nullptr; }
  const HingeInfo* flipper(int f) const {
    return flipper_hinge[f] ? &hinges[*flipper_hinge[f]] : nullptr;
  }
  double mass_kg = 0.0;  // the sum over bodies (massless moving links counted as above)

 private:
  btDynamicsWorld& world_;
};

}  // namespace crawlbench::sim
