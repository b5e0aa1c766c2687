// The belt contact model on hand-made contacts: direction, target velocity, grip and slide,
// side faces, and the drive's power.
#include "sim/belt_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace crawlbench::sim {
namespace {

using core::Vec3;

BeltContactInput under_track(double speed, const Vec3& v_rel = Vec3::Zero()) {
  BeltContactInput c;
  c.axis_W = Vec3::UnitY();    // a left track's axis
  c.n_out_W = -Vec3::UnitZ();  // contact below it, on flat ground
  c.v_rel_W = v_rel;
  c.belt_speed_mps = speed;
  return c;
}

TEST(BeltContact, UnderTheTrackTheBeltRunsBackAndPushesTheRobotForward) {
  const BeltRows rows = belt_rows(under_track(0.3), {});
  EXPECT_TRUE(rows.belt_direction_W.isApprox(-Vec3::UnitX()));
  EXPECT_TRUE(rows.target_velocity_W.isApprox(0.3 * Vec3::UnitX()));
  EXPECT_TRUE(rows.sliding);  // at rest the ground slips 0.3 m/s against the belt
}

TEST(BeltContact, GripsAtTheBeltSpeedAndSlidesAlongTheSlip) {
  BeltContactParams params;
  // Moving with the belt: no slip, rows along and across the belt.
  const BeltRows grip = belt_rows(under_track(0.3, Vec3(0.3, 0, 0)), params);
  EXPECT_FALSE(grip.sliding);
  EXPECT_TRUE(grip.row1_W.isApprox(-Vec3::UnitX()));
  EXPECT_NEAR(grip.row2_W.norm(), 1.0, 1e-12);
  // Turning on the spot: the point slides sideways at 0.2 m/s; row 1 along the slip, row 2
  // across it, scaled.
  const BeltRows slide = belt_rows(under_track(0.0, Vec3(0, 0.2, 0)), params);
  EXPECT_TRUE(slide.sliding);
  EXPECT_TRUE(slide.row1_W.isApprox(Vec3::UnitY()));
  EXPECT_NEAR(slide.row2_W.norm(), params.cross_slip_friction_scale, 1e-12);
  EXPECT_NEAR(slide.row2_W.dot(slide.row1_W), 0.0, 1e-12);
  // Hysteresis: a sliding point at 0.7 x the threshold keeps sliding; a gripping one grips.
  BeltContactInput near = under_track(0.0, Vec3(0.7 * params.slip_threshold_mps, 0, 0));
  EXPECT_FALSE(belt_rows(near, params).sliding);
  near.had_rows = near.was_sliding = true;
  EXPECT_TRUE(belt_rows(near, params).sliding);
}

TEST(BeltContact, ATiltedNormalStillGivesAUnitDirectionAtTheBeltSpeed) {
  // A track edge on a tilted piece: the normal 44 deg off the radial towards the axis, still
  // on the running surface (|axis . n| = 0.69 < 0.7).
  BeltContactInput c = under_track(0.4);
  const double a = core::deg_to_rad(44.0);
  c.n_out_W = Vec3(0, std::sin(a), -std::cos(a));
  ASSERT_TRUE(on_belt_surface(c.axis_W, c.n_out_W));
  const BeltRows rows = belt_rows(c, {});
  EXPECT_NEAR(rows.belt_direction_W.norm(), 1.0, 1e-12);
  EXPECT_NEAR(rows.belt_direction_W.dot(c.n_out_W), 0.0, 1e-12);
  EXPECT_NEAR(rows.target_velocity_W.norm(), 0.4, 1e-12);
  // The target velocity is tangential: the belt never pushes along the normal.
  EXPECT_NEAR(rows.target_velocity_W.dot(c.n_out_W), 0.0, 1e-12);
}

TEST(BeltContact, SideFacesAreNotRunningSurface) {
  EXPECT_FALSE(on_belt_surface(Vec3::UnitY(), Vec3::UnitY()));   // side plate
  EXPECT_FALSE(on_belt_surface(Vec3::UnitY(), -Vec3::UnitY()));  // the other side
  // 10 degrees off the side face (an edge contact's interpolated normal): still the side.
  const double a10 = 0.17453292519943295;  // rad
  EXPECT_FALSE(on_belt_surface(Vec3::UnitY(), Vec3(0, std::cos(a10), -std::sin(a10))));
  EXPECT_TRUE(on_belt_surface(Vec3::UnitY(), -Vec3::UnitZ()));
  EXPECT_TRUE(on_belt_surface(Vec3::UnitY(), Vec3::UnitX()));  // the front of the pulley
}

// The inner chamfer under a track, where a crawler straddling a piece rests: the rubber there
// moves with the belt, so the contact drives the robot forward like the running surface, at
// the full belt speed, along the belt (no sideways component from the tilted normal).
TEST(BeltContact, ChamfersDriveAlongTheBelt) {
  const double c45 = std::sqrt(0.5);
  BeltContactInput c;
  c.axis_W = Vec3::UnitY();
  c.n_out_W = Vec3(0, c45, -c45);  // lower inner chamfer of the left track
  c.belt_speed_mps = 0.3;
  ASSERT_TRUE(on_belt_surface(c.axis_W, c.n_out_W));
  const BeltRows rows = belt_rows(c, {});
  EXPECT_NEAR(rows.belt_direction_W.x(), -1.0, 1e-12);
  EXPECT_NEAR(rows.target_velocity_W.x(), 0.3, 1e-12);
  EXPECT_NEAR(rows.target_velocity_W.y(), 0.0, 1e-12);
  EXPECT_NEAR(rows.target_velocity_W.z(), 0.0, 1e-12);
}

TEST(BeltContact, TheDrivePowersForwardMotionAndBrakesBackwardPush) {
  const BeltRows rows = belt_rows(under_track(0.3, Vec3(0.3, 0, 0)), {});
  // Ground pushes the robot forward with 100 N: the drive delivers 30 W.
  EXPECT_NEAR(belt_drive_power(rows, 0.3, Vec3(100, 0, 0)), 30.0, 1e-12);
  // Holding the robot back (braking downhill): the drive absorbs.
  EXPECT_NEAR(belt_drive_power(rows, 0.3, Vec3(-50, 0, 0)), -15.0, 1e-12);
  // A force across the belt does no work on it.
  EXPECT_NEAR(belt_drive_power(rows, 0.3, Vec3(0, 80, 0)), 0.0, 1e-12);
}

}  // namespace
}  // namespace crawlbench::sim
