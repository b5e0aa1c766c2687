// The belt drive's bookkeeping on hand-made contact points: a side whose friction capacity
// exceeds its drive's force limit has its rows along the belt shortened to the limit (and only
// that side, and only those rows), and the drive's work is summed from the applied impulses.
#include "sim/belt_drive.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace crawlbench::sim {
namespace {

/// A belt point whose solver gave it `normal_Ns` of normal impulse and `along_Ns` along row 1.
btManifoldPoint solved_point(double normal_Ns, double along_Ns) {
  btManifoldPoint cp(btVector3(0, 0, 0), btVector3(0, 0, 0), btVector3(0, 0, 1), 0.0);
  cp.m_appliedImpulse = normal_Ns;
  cp.m_lateralFrictionDir1 = btVector3(1, 0, 0);
  cp.m_lateralFrictionDir2 = btVector3(0, 1, 0);
  cp.m_appliedImpulseLateral1 = along_Ns;
  cp.m_appliedImpulseLateral2 = 0.5;
  cp.m_contactMotion1 = 0.2;
  cp.m_contactMotion2 = 0.0;
  return cp;
}

BeltRows rows_along_x() {
  BeltRows rows;
  rows.belt_direction_W = core::Vec3(1, 0, 0);
  rows.row1_W = core::Vec3(1, 0, 0);
  rows.row2_W = core::Vec3(0, 1, 0);
  return rows;
}

TEST(BeltDrive, ASideOverItsForceLimitHasItsRowsAlongTheBeltShortenedToIt) {
  std::vector<btManifoldPoint> cps = {solved_point(10, 3), solved_point(10, 3), solved_point(1, 3)};
  std::vector<BeltPoint> points = {{&cps[0], rows_along_x(), 0.2, 1.0, 0},
                                   {&cps[1], rows_along_x(), 0.2, 1.0, 0},
                                   {&cps[2], rows_along_x(), 0.2, 1.0, 1}};
  // Left: mu * N = 1.5 * 20 = 30 N s of capacity against a 15 N s limit: scale 0.5.
  // Right: 1.5 N s, under the limit: untouched.
  limit_belt_drive_force(points, 15.0, 1.5);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(cps[i].m_lateralFrictionDir1.x(), 0.5);
    EXPECT_DOUBLE_EQ(cps[i].m_contactMotion1, 0.1);
    EXPECT_DOUBLE_EQ(cps[i].m_lateralFrictionDir2.y(), 1.0);  // the cross row keeps mu N
  }
  EXPECT_DOUBLE_EQ(cps[2].m_lateralFrictionDir1.x(), 1.0);
  EXPECT_DOUBLE_EQ(cps[2].m_contactMotion1, 0.2);
}

TEST(BeltDrive, TheDrivesWorkIsTheBeltSpeedTimesTheFrictionImpulseAgainstIt) {
  // A belt surface moving at 0.25 m/s along +x relative to the robot, and the ground pushing
  // the robot with 4 N s along -x: the drive did 0.25 * 4 = 1 J. The second point has the
  // robot as body 1 (sign -1): the solver's impulse there acts on the robot reversed.
  std::vector<btManifoldPoint> cps = {solved_point(10, -4), solved_point(10, 4)};
  cps[0].m_appliedImpulseLateral2 = 0.0;
  cps[1].m_appliedImpulseLateral2 = 0.0;
  const std::vector<BeltPoint> points = {{&cps[0], rows_along_x(), 0.25, 1.0, 0},
                                         {&cps[1], rows_along_x(), 0.25, -1.0, 1}};
  double work_J = 2.0;  // added to what the joints did
  add_belt_drive_work(points, work_J);
  EXPECT_DOUBLE_EQ(work_J, 2.0 + 1.0 + 1.0);
  // Cross-row impulses do no drive work.
  cps[0].m_appliedImpulseLateral2 = 7.0;
  double cross_J = 0.0;
  add_belt_drive_work({points[0]}, cross_J);
  EXPECT_DOUBLE_EQ(cross_J, 1.0);
}

}  // namespace
}  // namespace crawlbench::sim
