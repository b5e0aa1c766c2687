// The resting geometry of rubble on hand-made boxes: the column through a box, how far a box
// must be lifted to rest on another, the contacts it then has, and whether its centre of mass
// is held inside them.
#include "terrain/resting.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace crawlbench::terrain::resting {
namespace {

/// An axis-aligned box [x0, x1] x [y0, y1] x [z0, z1] with its 12 edges and 6 planes.
Convex box(double x0, double x1, double y0, double y1, double z0, double z1, bool loose = false) {
  Convex c;
  for (int i = 0; i < 8; ++i) {
    c.vertices.emplace_back(i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0);
  }
  for (uint32_t i = 0; i < 8; ++i) {
    for (uint32_t bit : {1u, 2u, 4u}) {
      if (!(i & bit)) c.edges.emplace_back(i, i | bit);
    }
  }
  c.planes = {{Vec3(1, 0, 0), x1},   {Vec3(-1, 0, 0), -x0}, {Vec3(0, 1, 0), y1},
              {Vec3(0, -1, 0), -y0}, {Vec3(0, 0, 1), z1},   {Vec3(0, 0, -1), -z0}};
  c.loose = loose;
  update_bounds(c);
  return c;
}

TEST(Resting, TheColumnThroughABoxIsItsHeightInsideAndNothingOutside) {
  const Convex b = box(0, 1, 0, 1, 0.2, 0.5);
  double lo = 0, hi = 0;
  ASSERT_TRUE(column(b, 0.5, 0.5, lo, hi));
  EXPECT_NEAR(lo, 0.2, 1e-12);
  EXPECT_NEAR(hi, 0.5, 1e-12);
  EXPECT_FALSE(column(b, 1.5, 0.5, lo, hi));
  double up_lo = 0, up_hi = 0;
  ASSERT_TRUE(column_normals(b, 0.5, 0.5, lo, hi, up_lo, up_hi));
  EXPECT_NEAR(up_hi, 1.0, 1e-12);  // the top face is level
  EXPECT_NEAR(up_lo, 1.0, 1e-12);  // and so is the bottom, seen from below
}

TEST(Resting, ABoxDroppedOnAnotherIsLiftedToItsTopAndRestsOnIt) {
  const Convex below = box(0, 1, 0, 1, 0.0, 0.3);
  Convex above = box(0.2, 0.8, 0.2, 0.8, 0.1, 0.2);  // sunk 0.2 m into `below`
  const double lift = lift_onto(above, below, -1.0);
  EXPECT_NEAR(lift, 0.2, 1e-12);  // bottom 0.1 -> 0.3
  // A box beside it (no overlap seen from above) needs no lift: the best so far stands.
  const Convex beside = box(2, 3, 0, 1, 0.0, 0.5);
  EXPECT_EQ(lift_onto(above, beside, -1.0), -1.0);
  // Lifted, it touches `below` over its whole bottom: its corners are contacts, not the ground.
  above = box(0.2, 0.8, 0.2, 0.8, 0.3, 0.4);
  const std::vector<Convex> placed = {below};
  const Contacts c = contacts_of(above, placed, {0}, false);
  EXPECT_FALSE(c.ground);
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_GE(c.points.size(), 4u);
  EXPECT_TRUE(is_stable(c, Vec3(0.5, 0.5, 0.35)));
}

TEST(Resting, ACentreOfMassOverTheEdgeOfItsSupportIsNotStable) {
  // A long plank on a narrow block: held only while its centre of mass is over the block.
  const Convex block = box(0, 0.2, 0, 1, 0.0, 0.3);
  const Convex plank = box(-0.5, 0.15, 0.3, 0.7, 0.3, 0.32);
  const Contacts c = contacts_of(plank, {block}, {0}, false);
  ASSERT_EQ(c.pieces.size(), 1u);
  EXPECT_TRUE(is_stable(c, Vec3(0.1, 0.5, 0.31)));
  EXPECT_FALSE(is_stable(c, Vec3(-0.175, 0.5, 0.31)));  // the plank's centre: over thin air
  // Within the stability margin of the edge is not enough either.
  EXPECT_FALSE(is_stable(c, Vec3(0.001, 0.5, 0.31)));
  // A static piece does not count a loose one as support.
  const Convex loose_block = box(0, 0.2, 0, 1, 0.0, 0.3, /*loose=*/true);
  EXPECT_TRUE(contacts_of(plank, {loose_block}, {0}, /*static_only=*/true).points.empty());
  // On the ground: every bottom corner is a contact.
  const Contacts ground = contacts_of(box(0, 1, 0, 1, 0.0, 0.1), {}, {}, false);
  EXPECT_TRUE(ground.ground);
  EXPECT_EQ(ground.points.size(), 4u);
}

TEST(Resting, TheHullOfPointsAndTheDistanceInsideIt) {
  const std::vector<Vec2> hull =
      hull_2d({Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1), Vec2(0.5, 0.5), Vec2(0.5, 0)});
  EXPECT_EQ(hull.size(), 4u);  // the inner point and the collinear one dropped
  EXPECT_NEAR(inside_distance(hull, Vec2(0.5, 0.5)), 0.5, 1e-12);
  EXPECT_NEAR(inside_distance(hull, Vec2(0.9, 0.5)), 0.1, 1e-12);
  EXPECT_LT(inside_distance(hull, Vec2(1.2, 0.5)), 0.0);
  EXPECT_GE(stability_margin(0.0), kMinMargin);
  EXPECT_NEAR(stability_margin(1.0), kTanTipAngle, 1e-12);  // 1 m up: tan(8 deg) > 2 mm
}

}  // namespace
}  // namespace crawlbench::terrain::resting
