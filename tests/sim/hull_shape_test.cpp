#include "sim/hull_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.hpp"
#include "sim_fixture.hpp"

namespace crawlbench::sim {
namespace {

using core::Vec3;

// The highest value of d . p over the hull's vertices, as a scan finds it.
double scan_max(const ClimbingHullShape& hull, const btVector3& d) {
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < hull.getNumPoints(); ++i) best = std::max(best, d.dot(hull.getPoints()[i]));
  return best;
}

// Axis directions and diagonals (where faces tie) and random ones, in an order that walks.
std::vector<btVector3> directions(core::Rng& rng) {
  std::vector<btVector3> out;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x != 0 || y != 0 || z != 0) out.emplace_back(x, y, z);
      }
    }
  }
  for (int k = 0; k < 3000; ++k) {
    out.emplace_back(rng.normal(), rng.normal(), rng.normal());
    if (k % 3 == 0) out.push_back(-out.back());  // jumps across the hull, not only small turns
  }
  return out;
}

void expect_climbs_to_the_maximum(const ClimbingHullShape& hull, const char* what) {
  ASSERT_TRUE(hull.climbs()) << what;
  EXPECT_EQ(hull.getShapeType(), CUSTOM_POLYHEDRAL_SHAPE_TYPE) << what;
  ASSERT_NE(hull.getConvexPolyhedron(), nullptr) << what;  // contact clipping keeps its faces
  core::Rng rng(3);
  for (const btVector3& d : directions(rng)) {
    const btVector3 support = hull.localGetSupportingVertexWithoutMargin(d);
    ASSERT_EQ(d.dot(support), scan_max(hull, d))
        << what << " direction " << d.x() << " " << d.y() << " " << d.z();
  }
}

TEST(ClimbingHullShape, FindsTheScansMaximumOnEveryBeltPieceOfTheCrawler) {
  int hulls = 0;
  for (const auto& link : testing::crawler().links) {
    for (const auto& shape : link.collisions) {
      if (shape.kind != robot::ShapeKind::kConvexMesh) continue;
      const ClimbingHullShape hull(shape.hull_points_S, 0.002);
      if (hull.getNumPoints() < ClimbingHullShape::kMinClimbingVertices) {
        EXPECT_FALSE(hull.climbs()) << link.name;  // the chassis and the track straights
        continue;
      }
      expect_climbs_to_the_maximum(hull, link.name.c_str());
      ++hulls;
    }
  }
  EXPECT_EQ(hulls, 12);  // the rounded ends: 2 per track, 2 per flipper
}

TEST(ClimbingHullShape, FindsTheScansMaximumOnRandomAndSymmetricHulls) {
  core::Rng rng(11);
  std::vector<Vec3> cloud, sphere, box;
  for (int k = 0; k < 300; ++k) {
    cloud.emplace_back(rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1), rng.uniform(-0.05, 0.05));
    const Vec3 d(rng.normal(), rng.normal(), rng.normal());
    sphere.push_back(0.1 * d.normalized());
  }
  for (int k = 0; k < 8; ++k)
    box.emplace_back(k & 1 ? 0.3 : -0.3, k & 2 ? 0.1 : -0.1, k & 4 ? 0.05 : -0.05);
  box.emplace_back(0, 0, 0);  // an interior point, dropped
  expect_climbs_to_the_maximum(ClimbingHullShape(cloud, 0.002), "random cloud");
  expect_climbs_to_the_maximum(ClimbingHullShape(sphere, 0.002), "points on a sphere");
  const ClimbingHullShape cuboid(box, 0.002, 2);  // small hulls scan unless told otherwise
  EXPECT_FALSE(ClimbingHullShape(box, 0.002).climbs());
  expect_climbs_to_the_maximum(cuboid, "box");
  EXPECT_EQ(cuboid.getNumPoints(), 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cuboid.neighbours(i).size(), 3u) << "a box's corner";
}

TEST(ClimbingHullShape, AFlatPointSetClimbsItsPolygonAndASinglePointIsScanned) {
  const std::vector<Vec3> square = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0),
                                    Vec3(0.5, 0.5, 0)};
  const ClimbingHullShape flat(square, 0.002, 2);
  EXPECT_EQ(flat.getNumPoints(), 4);
  expect_climbs_to_the_maximum(flat, "square");
  const ClimbingHullShape point({Vec3(1, 2, 3), Vec3(1, 2, 3)}, 0.002, 0);
  EXPECT_FALSE(point.climbs());
  EXPECT_EQ(point.getShapeType(), CONVEX_HULL_SHAPE_PROXYTYPE);
  EXPECT_EQ(point.localGetSupportingVertexWithoutMargin(btVector3(1, 0, 0)), btVector3(1, 2, 3));
}

TEST(ClimbingHullShape, AScaledHullClimbsInTheScaledDirection) {
  core::Rng rng(2);
  std::vector<Vec3> sphere;
  for (int k = 0; k < 200; ++k)
    sphere.push_back(Vec3(rng.normal(), rng.normal(), rng.normal()).normalized());
  ClimbingHullShape hull(sphere, 0.002);
  btConvexHullShape scanned;
  for (int i = 0; i < hull.getNumPoints(); ++i)
    scanned.addPoint(hull.getUnscaledPoints()[i], false);
  hull.setLocalScaling(btVector3(3.0, 0.5, 1.5));
  scanned.setLocalScaling(btVector3(3.0, 0.5, 1.5));
  for (int k = 0; k < 2000; ++k) {
    const btVector3 d(rng.normal(), rng.normal(), rng.normal());
    ASSERT_EQ(d.dot(hull.localGetSupportingVertexWithoutMargin(d)),
              d.dot(scanned.localGetSupportingVertexWithoutMargin(d)));
  }
}

TEST(ClimbingHullShape, TheMarginIsAddedAlongTheDirection) {
  const std::vector<Vec3> tetra = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const ClimbingHullShape hull(tetra, 0.01, 2);
  const btVector3 with_margin = hull.localGetSupportingVertex(btVector3(0, 0, 2));
  EXPECT_NEAR(with_margin.z(), 1.01, 1e-12);
  EXPECT_NEAR(hull.getMargin(), 0.01, 1e-15);
}

}  // namespace
}  // namespace crawlbench::sim
