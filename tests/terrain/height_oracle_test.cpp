#include "terrain/height_oracle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "mesh_checks.hpp"
#include "terrain/mesh_builder.hpp"

namespace crawlbench::terrain {
namespace {

using core::Vec2;
using core::Vec3;

TEST(HeightOracle, EmptyMeshHasNoSurface) {
  TerrainMesh mesh;
  HeightOracle oracle(mesh);
  EXPECT_TRUE(std::isinf(oracle.height_at(0, 0)));
  EXPECT_LT(oracle.height_at(0, 0), 0);
}

TEST(HeightOracle, HighestOfStackedBoxes) {
  TerrainMesh mesh;
  add_box(mesh, Vec3(-5, -5, -1), Vec3(5, 5, 0));
  add_box(mesh, Vec3(1, -1, -0.05), Vec3(2, 1, 0.3));
  add_box(mesh, Vec3(1.5, -0.5, 0.3), Vec3(1.8, 0.5, 0.45));
  HeightOracle oracle(mesh);
  EXPECT_DOUBLE_EQ(oracle.height_at(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(oracle.height_at(1.2, 0.9), 0.3);
  EXPECT_DOUBLE_EQ(oracle.height_at(1.6, 0.0), 0.45);
  EXPECT_TRUE(std::isinf(oracle.height_at(6, 0)));
  // Exactly on a shared edge the surface is still found.
  EXPECT_DOUBLE_EQ(oracle.height_at(5, 5), 0.0);
}

// A query tests a bucket's facets from the highest top down and stops at the first top not
// above what it has found: with 60 overlapping boxes of random heights in one bucket, every
// answer is still the highest box over the point, and slopes whose tops rise above the boxes
// (but not their surface where queried) do not end the search early.
TEST(HeightOracle, TheHighestOfManyOverlappingFacetsInOneBucket) {
  TerrainMesh mesh;
  add_box(mesh, Vec3(-3, -3, -1), Vec3(3, 3, 0));
  core::Rng rng(5);
  struct Box {
    double x0, y0, x1, y1, z;
  };
  std::vector<Box> boxes;
  for (int k = 0; k < 60; ++k) {
    const double x = rng.uniform(-2.5, 2.0), y = rng.uniform(-2.5, 2.0);
    boxes.push_back(
        {x, y, x + rng.uniform(0.1, 0.5), y + rng.uniform(0.1, 0.5), rng.uniform(0.01, 1)});
    add_box(mesh, Vec3(boxes.back().x0, boxes.back().y0, -0.5),
            Vec3(boxes.back().x1, boxes.back().y1, boxes.back().z));
  }
  // A ramp from 0 at x = -3 to 2 m at x = 3 along y in [2.5, 3]: its facets' tops are above
  // every box, its surface at the query mostly below.
  const size_t base = mesh.vertices_W.size();
  mesh.vertices_W.insert(mesh.vertices_W.end(),
                         {Vec3(-3, 2.5, 0), Vec3(3, 2.5, 2), Vec3(3, 3, 2), Vec3(-3, 3, 0)});
  const auto b = static_cast<uint32_t>(base);
  mesh.triangles.push_back({b, b + 1, b + 2});
  mesh.triangles.push_back({b, b + 2, b + 3});
  const HeightOracle one_bucket(mesh, 10.0);
  for (int k = 0; k < 5000; ++k) {
    const double x = rng.uniform(-3, 3), y = rng.uniform(-3, 3);
    double expected = 0.0;
    for (const Box& box : boxes) {
      if (x >= box.x0 && x <= box.x1 && y >= box.y0 && y <= box.y1) {
        expected = std::max(expected, box.z);
      }
    }
    if (y >= 2.5) expected = std::max(expected, (x + 3) / 3);
    ASSERT_NEAR(one_bucket.height_at(x, y), expected, 1e-12) << x << ", " << y;
  }
}

TEST(HeightOracle, InclinedPlaneIsExact) {
  TerrainMesh mesh;
  const std::vector<double> xs = {0, 1, 2, 3};
  const std::vector<double> ys = {-1, 0, 1};
  std::vector<double> z;
  for (double y : ys) {
    for (double x : xs) z.push_back(0.5 * x - 0.25 * y + 1.0);
  }
  add_heightfield(mesh, xs, ys, z, -1.0);
  HeightOracle oracle(mesh);
  core::Rng rng(3);
  for (int k = 0; k < 1000; ++k) {
    const double x = rng.uniform(0, 3);
    const double y = rng.uniform(-1, 1);
    EXPECT_NEAR(oracle.height_at(x, y), 0.5 * x - 0.25 * y + 1.0, 1e-12);
  }
}

TEST(HeightOracle, AgreesWithRayCastOnTiltedPrisms) {
  TerrainMesh mesh;
  add_box(mesh, Vec3(-3, -3, -1), Vec3(3, 3, 0));
  core::Rng rng(11);
  for (int k = 0; k < 40; ++k) {
    const std::vector<Vec2> triangle = {Vec2(0, 0), Vec2(0.3, 0), Vec2(0.1, 0.2)};
    const core::Pose X =
        core::make_pose(Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0, 0.5)),
                        rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3));
    add_prism(mesh, triangle, 0.25, X);
  }
  int mismatches = 0;
  const double worst = testing::oracle_vs_ray_cast(mesh, 10000, 5, &mismatches);
  EXPECT_EQ(mismatches, 0);
  EXPECT_LT(worst, 1e-3);
}

TEST(HeightOracle, BucketSizeDoesNotChangeAnswers) {
  TerrainMesh mesh;
  add_box(mesh, Vec3(-3, -3, -1), Vec3(3, 3, 0));
  add_box(mesh, Vec3(0.1, 0.1, -0.1), Vec3(0.7, 0.3, 0.2));
  HeightOracle fine(mesh, 0.01);
  HeightOracle coarse(mesh, 2.0);
  core::Rng rng(2);
  for (int k = 0; k < 2000; ++k) {
    const double x = rng.uniform(-3, 3);
    const double y = rng.uniform(-3, 3);
    EXPECT_EQ(fine.height_at(x, y), coarse.height_at(x, y));
  }
}

TEST(DebrisHeights, SeesEachLoosePieceWhereItIsNow) {
  // A 0.2 x 0.2 x 0.1 m box as a loose piece, its frame at its centre.
  TerrainMesh box;
  add_box(box, Vec3(-0.1, -0.1, -0.05), Vec3(0.1, 0.1, 0.05));
  LoosePiece piece;
  piece.vertices_P = box.vertices_W;
  piece.triangles = box.triangles;
  piece.X_WP = core::make_pose(Vec3(1.0, 0.0, 0.05), 0, 0, 0);
  DebrisHeights debris({piece});
  EXPECT_NEAR(debris.height_at(1.0, 0.0), 0.10, 1e-12);
  EXPECT_NEAR(debris.height_at(1.09, 0.09), 0.10, 1e-12);
  EXPECT_EQ(debris.height_at(1.2, 0.0), -std::numeric_limits<double>::infinity());
  // Pushed 0.5 m along y and tipped 90 deg about x: now 0.2 m tall there, gone from before.
  debris.set_poses({core::make_pose(Vec3(1.0, 0.5, 0.1), core::kPi / 2, 0, 0)});
  EXPECT_NEAR(debris.height_at(1.0, 0.5), 0.20, 1e-12);
  EXPECT_NEAR(debris.height_at(1.0, 0.54), 0.20, 1e-12);
  EXPECT_EQ(debris.height_at(1.0, 0.56), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(debris.height_at(1.0, 0.0), -std::numeric_limits<double>::infinity());
}

TEST(DebrisHeights, ManyPiecesAnswerAsEachAloneWouldAfterTheyMove) {
  // The grid that picks a query's candidate pieces must not lose one, nor the skip of pieces
  // whose top is below the best so far: the height over any point is the highest of what each
  // piece alone reports there, the boxes' edges included.
  core::Rng rng(5);
  std::vector<LoosePiece> pieces;
  for (int k = 0; k < 300; ++k) {
    TerrainMesh box;
    const double s = rng.uniform(0.02, 0.3);
    add_box(box, Vec3(-s, -0.5 * s, -0.05), Vec3(s, 0.5 * s, 0.05));
    LoosePiece piece;
    piece.vertices_P = box.vertices_W;
    piece.triangles = box.triangles;
    pieces.push_back(piece);
  }
  std::vector<DebrisHeights> alone;
  for (const LoosePiece& p : pieces) alone.emplace_back(std::vector<LoosePiece>{p});
  DebrisHeights all(pieces);
  for (int round = 0; round < 3; ++round) {
    std::vector<core::Pose> poses;
    // The last round spreads the pieces over 600 m: more cells than the grid allows at its
    // usual size, so it grows its cells.
    const double spread = round == 2 ? 300.0 : 3.0;
    for (size_t k = 0; k < pieces.size(); ++k) {
      poses.push_back(core::make_pose(
          Vec3(rng.uniform(-spread, spread), rng.uniform(-spread, spread), rng.uniform(0, 0.3)),
          rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-3, 3)));
      alone[k].set_poses({poses.back()});
    }
    all.set_poses(poses);
    int hits = 0;
    for (int q = 0; q < 20000; ++q) {
      const size_t near = static_cast<size_t>(rng.uniform(0, static_cast<double>(pieces.size())));
      // Half the queries near a piece's centre, half anywhere (and beyond the field).
      const Vec3 centre = poses[std::min(near, pieces.size() - 1)].translation();
      const double x =
          q % 2 ? centre.x() + rng.uniform(-0.2, 0.2) : rng.uniform(-spread - 1, spread + 1);
      const double y =
          q % 2 ? centre.y() + rng.uniform(-0.2, 0.2) : rng.uniform(-spread - 1, spread + 1);
      double expected = -std::numeric_limits<double>::infinity();
      for (const DebrisHeights& one : alone) expected = std::max(expected, one.height_at(x, y));
      ASSERT_EQ(all.height_at(x, y), expected) << "round " << round << " at " << x << ", " << y;
      // With the ground's height known, pieces not above it are skipped: the same maximum.
      const double floor = rng.uniform(-0.1, 0.4);
      ASSERT_EQ(all.height_at(x, y, floor), std::max(floor, expected)) << "floor " << floor;
      hits += std::isfinite(expected);
    }
    EXPECT_GT(hits, 2500) << "round " << round;  // enough queries land on a piece
  }
}

}  // namespace
}  // namespace crawlbench::terrain
