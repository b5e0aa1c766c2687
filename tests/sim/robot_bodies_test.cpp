// The robot's Bullet bodies built from hand-written URDFs: links joined by fixed joints are one
// body with their summed mass and mass-weighted centre, hinges for the rest, flippers found, a
// massless moving link made light instead of singular, the refusals, and that everything
// leaves the world with the object. Also the part a contact on each kind of shape touches.
#include "sim/robot_bodies.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "empty_world.hpp"
#include "robot/robot_model.hpp"
#include "sim/bullet_convert.hpp"

namespace crawlbench::sim {
namespace {

using testing::EmptyWorld;

std::string inertial(double mass_kg, const std::string& xyz = "0 0 0") {
  return "<inertial><origin xyz=\"" + xyz + "\"/><mass value=\"" + std::to_string(mass_kg) +
         "\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
         "</inertial>";
}

const std::string kBox = "<collision><geometry><box size=\"0.4 0.3 0.1\"/></geometry></collision>";

/// base (10 kg) + mount (2 kg, fixed, 0.3 m ahead) + flipper (1 kg, revolute) + roller (no
/// inertial, continuous). base_mass_kg = 0: neither base nor mount has an inertial.
std::string robot_urdf(const std::string& third_joint = "revolute", double base_mass_kg = 10.0) {
  return "<robot name=\"r\">"
         "<link name=\"base\">" +
         (base_mass_kg > 0 ? inertial(base_mass_kg) : std::string()) + kBox +
         "</link>"
         "<link name=\"mount\">" +
         (base_mass_kg > 0 ? inertial(2.0) : std::string()) + kBox +
         "</link>"
         "<link name=\"flipper\">" +
         inertial(1.0) + kBox +
         "</link>"
         "<link name=\"roller\">" +
         kBox +
         "</link>"
         "<joint name=\"mount_joint\" type=\"fixed\"><parent link=\"base\"/><child "
         "link=\"mount\"/><origin xyz=\"0.3 0 0\"/></joint>"
         "<joint name=\"flipper_joint\" type=\"" +
         third_joint +
         "\"><parent link=\"mount\"/><child link=\"flipper\"/><origin xyz=\"0.2 0 0\"/>"
         "<axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"50\" velocity=\"2\"/>"
         "</joint>"
         "<joint name=\"roller_joint\" type=\"continuous\"><parent link=\"base\"/><child "
         "link=\"roller\"/><origin xyz=\"-0.2 0 0\"/><axis xyz=\"0 1 0\"/></joint>"
         "</robot>";
}

TEST(RobotBodies, FixedJointsMergeLinksAndTheOtherJointsBecomeHinges) {
  robot::RobotModel model = robot::load_urdf_string(robot_urdf(), ".");
  const int flipper_joint = *model.find_joint("flipper_joint");
  model.flipper_joints = {flipper_joint, -1, -1, -1};
  EmptyWorld w;
  {
    const RobotBodies robot(model, core::Pose::Identity(), {0, 0, 0, 0}, 0.004, 0.01, w.world);
    ASSERT_EQ(robot.bodies.size(), 3u);  // base+mount, flipper, roller
    const int base = *model.find_link("base");
    const int mount = *model.find_link("mount");
    EXPECT_EQ(robot.body_of_link[base], robot.body_of_link[mount]);
    EXPECT_EQ(robot.body_of_link[base], 0);
    // 10 kg at x = 0 and 2 kg at x = 0.3: the body's centre of mass at x = 0.05.
    EXPECT_NEAR(1.0 / robot.bodies[0].body->getInvMass(), 12.0, 1e-12);
    EXPECT_NEAR(robot.bodies[0].body->getCenterOfMassPosition().x(), 0.05, 1e-12);
    // The roller has no inertial: 1 g, so that the solver is not singular.
    const int roller_body = robot.body_of_link[*model.find_link("roller")];
    EXPECT_NEAR(1.0 / robot.bodies[roller_body].body->getInvMass(),
                RobotBodies::kMasslessLinkMass_kg, 1e-15);
    EXPECT_NEAR(robot.mass_kg, 12.0 + 1.0 + RobotBodies::kMasslessLinkMass_kg, 1e-12);
    // Two hinges, none for the fixed joint; the flipper's found, with its stops.
    ASSERT_EQ(robot.hinges.size(), 2u);
    EXPECT_FALSE(robot.hinge_of_joint[*model.find_joint("mount_joint")].has_value());
    ASSERT_NE(robot.flipper(0), nullptr);
    const HingeInfo& flipper = *robot.flipper(0);
    EXPECT_TRUE(flipper.limited);
    EXPECT_TRUE(flipper.stop != nullptr);
    EXPECT_EQ(flipper.lower, -1.0);
    EXPECT_NEAR(robot.hinge_angle(flipper), 0.0, 1e-12);
    EXPECT_FALSE(robot.hinges[*robot.hinge_of_joint[*model.find_joint("roller_joint")]].limited);
    EXPECT_EQ(robot.flipper(1), nullptr);
    EXPECT_EQ(w.world.getNumCollisionObjects(), 3);
    EXPECT_EQ(w.world.getNumConstraints(), 3);  // two hinges and the flipper's stops
  }
  EXPECT_EQ(w.world.getNumCollisionObjects(), 0);
  EXPECT_EQ(w.world.getNumConstraints(), 0);
}

TEST(RobotBodies, AFlipperStartsAtItsInitialAngle) {
  robot::RobotModel model = robot::load_urdf_string(robot_urdf(), ".");
  model.flipper_joints = {*model.find_joint("flipper_joint"), -1, -1, -1};
  EmptyWorld w;
  const RobotBodies robot(model, core::Pose::Identity(), {0.4, 0, 0, 0}, 0.004, 0.01, w.world);
  EXPECT_NEAR(robot.hinge_angle(*robot.flipper(0)), 0.4, 1e-9);
}

TEST(RobotBodies, APrismaticJointOrAMasslessRootIsRefusedBeforeTheWorldIsTouched) {
  EmptyWorld w;
  const robot::RobotModel prismatic = robot::load_urdf_string(robot_urdf("prismatic"), ".");
  EXPECT_THROW(RobotBodies(prismatic, core::Pose::Identity(), {0, 0, 0, 0}, 0.004, 0.01, w.world),
               core::InputError);
  const robot::RobotModel massless = robot::load_urdf_string(robot_urdf("revolute", 0.0), ".");
  EXPECT_THROW(RobotBodies(massless, core::Pose::Identity(), {0, 0, 0, 0}, 0.004, 0.01, w.world),
               core::InputError);
  EXPECT_EQ(w.world.getNumCollisionObjects(), 0);
}

TEST(RobotBodies, AContactsPartFollowsItsShapeAndWhereOnABeltItIs) {
  ChildInfo hull;
  ChildInfo sensor;
  sensor.sensor = true;
  ChildInfo flipper_plate;
  flipper_plate.flipper = 2;
  ChildInfo main_belt;
  main_belt.belt = 0;
  main_belt.main_belt = true;
  ChildInfo flipper_belt;
  flipper_belt.belt = 1;
  flipper_belt.flipper = 2;
  const core::Vec3 axis(0, 1, 0);       // a belt circulating about y
  const core::Vec3 down(0, 0, -1);      // its running surface underneath
  const core::Vec3 sideways(0, -1, 0);  // its rim
  EXPECT_EQ(contact_part(hull, axis, down), RobotPart::kHull);
  EXPECT_EQ(contact_part(sensor, axis, down), RobotPart::kSensor);
  EXPECT_EQ(contact_part(flipper_plate, axis, down), RobotPart::kFlipperSide);
  EXPECT_EQ(contact_part(main_belt, axis, down), RobotPart::kMainBelt);
  EXPECT_EQ(contact_part(main_belt, axis, sideways), RobotPart::kHull);
  EXPECT_EQ(contact_part(flipper_belt, axis, down), RobotPart::kFlipperBelt);
  EXPECT_EQ(contact_part(flipper_belt, axis, sideways), RobotPart::kFlipperSide);
}

}  // namespace
}  // namespace crawlbench::sim
