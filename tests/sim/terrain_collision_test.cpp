// The terrain's collision bodies on hand-made meshes: which edges count as flat or concave
// (their contacts take the face normal), the internal-edge fix on single contact points, the
// loose pieces' poses, the refusals, and that the bodies leave the world with the object.
#include "sim/terrain_collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "empty_world.hpp"
#include "sim/bullet_convert.hpp"

namespace crawlbench::sim {
namespace {

using testing::EmptyWorld;

/// Two triangles over the unit square [0,1]² whose shared edge is the diagonal (0,0)-(1,1);
/// the far corners are raised by `corner_z` (0: flat; > 0 a valley along the diagonal; < 0 a
/// ridge). Triangle 0 is (0,0) (1,0) (1,1), triangle 1 is (0,0) (1,1) (0,1), both facing +z.
terrain::TerrainMesh folded_square(double corner_z, bool duplicate_vertices = false) {
  terrain::TerrainMesh mesh;
  if (!duplicate_vertices) {
    mesh.vertices_W = {{0, 0, 0}, {1, 0, corner_z}, {1, 1, 0}, {0, 1, corner_z}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  } else {  // each triangle with its own copies, as some generators write faces
    mesh.vertices_W = {{0, 0, 0}, {1, 0, corner_z}, {1, 1, 0},
                       {0, 0, 0}, {1, 1, 0},        {0, 1, corner_z}};
    mesh.triangles = {{0, 1, 2}, {3, 4, 5}};
  }
  return mesh;
}

/// Which edge of triangle 0 is the diagonal: (v2, v0), index 2.
constexpr int kDiagonalOfTriangle0 = 2;
/// And of triangle 1: (v0, v1), index 0.
constexpr int kDiagonalOfTriangle1 = 0;

TEST(TerrainCollision, TheSeamOfTwoCoplanarTrianglesIsSmoothTheBorderIsNot) {
  EmptyWorld w;
  const TerrainCollision terrain(folded_square(0.0), 0.004, w.world);
  ASSERT_EQ(terrain.triangle_count(), 2u);
  EXPECT_TRUE(terrain.smooth_edge(0, kDiagonalOfTriangle0));
  EXPECT_TRUE(terrain.smooth_edge(1, kDiagonalOfTriangle1));
  EXPECT_FALSE(terrain.smooth_edge(0, 0));  // (0,0)-(1,0): on the border, one triangle only
  EXPECT_FALSE(terrain.smooth_edge(1, 2));
  EXPECT_NEAR(terrain.triangle_normal(0).z(), 1.0, 1e-15);
  EXPECT_EQ(terrain.min_z(), 0.0);
}

TEST(TerrainCollision, ARidgeIsAnEdgeAValleyAndDuplicatedVerticesAreNot) {
  EmptyWorld w;
  // Corners 0.2 m below the diagonal: a ridge (convex), whose edge normals are real.
  const TerrainCollision ridge(folded_square(-0.2), 0.004, w.world);
  EXPECT_FALSE(ridge.smooth_edge(0, kDiagonalOfTriangle0));
  EXPECT_FALSE(ridge.smooth_edge(1, kDiagonalOfTriangle1));
  EXPECT_EQ(ridge.min_z(), -0.2);
  // Corners above: a valley (concave): nothing can touch its edge from above but the faces.
  const TerrainCollision valley(folded_square(0.2), 0.004, w.world);
  EXPECT_TRUE(valley.smooth_edge(0, kDiagonalOfTriangle0));
  EXPECT_TRUE(valley.smooth_edge(1, kDiagonalOfTriangle1));
  // Copies of the same points are welded (to 1 µm): the seam is found all the same.
  const TerrainCollision copies(folded_square(0.0, true), 0.004, w.world);
  EXPECT_TRUE(copies.smooth_edge(0, kDiagonalOfTriangle0));
  EXPECT_TRUE(copies.smooth_edge(1, kDiagonalOfTriangle1));
  // A 0.5° fold is flat within the 1° tolerance; a 2° fold is not.
  const double half = std::sqrt(0.5);  // distance of a far corner from the diagonal
  const TerrainCollision slight(folded_square(-half * std::tan(0.25 * M_PI / 180)), 0.004, w.world);
  EXPECT_TRUE(slight.smooth_edge(0, kDiagonalOfTriangle0));
  const TerrainCollision fold(folded_square(-half * std::tan(1.0 * M_PI / 180)), 0.004, w.world);
  EXPECT_FALSE(fold.smooth_edge(0, kDiagonalOfTriangle0));
}

/// A contact of a robot body (B) 2 mm into the terrain (A) at `p`, with the normal a convex
/// shape would get from the edge it touches: tilted by 30° about the x axis.
TEST(TerrainCollision, OnlyPointsNearARidgeAreNearACrease) {
  EmptyWorld w;
  const TerrainCollision ridge(folded_square(-0.2), 0.004, w.world);
  const TerrainCollision flat(folded_square(0.0), 0.004, w.world);
  const TerrainCollision valley(folded_square(0.2), 0.004, w.world);
  // 5 mm off the diagonal of triangle 0 (below it in y), and 3 cm off it.
  const btVector3 near_diagonal(0.5 + 0.0035, 0.5 - 0.0035, 0.0);
  const btVector3 away(0.5 + 0.021, 0.5 - 0.021, 0.0);
  EXPECT_TRUE(ridge.near_crease(0, near_diagonal, 0.01));
  EXPECT_FALSE(ridge.near_crease(0, away, 0.01));
  EXPECT_TRUE(ridge.near_crease(0, away, 0.05));
  // A flat seam, a valley and the border are not creases.
  EXPECT_FALSE(flat.near_crease(0, near_diagonal, 0.01));
  EXPECT_FALSE(valley.near_crease(0, near_diagonal, 0.01));
  EXPECT_FALSE(
      ridge.near_crease(0, btVector3(0.5, 0.001, 0.0), 0.01));  // by the (0,0)-(1,0) border
  EXPECT_FALSE(ridge.near_crease(7, near_diagonal, 0.01));      // no such triangle
}

btManifoldPoint robot_contact(const btVector3& p, int triangle) {
  const btVector3 tilted = btVector3(0, std::sin(0.5236), -std::cos(0.5236));  // B to A: down
  const btVector3 on_robot = p - btVector3(0, 0, 0.002);
  btManifoldPoint cp(p, on_robot, tilted, -0.002);
  cp.m_positionWorldOnA = p;
  cp.m_positionWorldOnB = on_robot;
  cp.m_index0 = triangle;
  cp.m_index1 = -1;
  return cp;
}

TEST(TerrainCollision, AContactAtAFlatSeamTakesTheFaceNormalAndItsDepthAlongIt) {
  EmptyWorld w;
  const TerrainCollision terrain(folded_square(0.0), 0.004, w.world);
  // 5 mm from the diagonal, on triangle 0.
  const btVector3 near_seam(0.5 + 0.0035, 0.5 - 0.0035, 0.0);
  btManifoldPoint cp = robot_contact(near_seam, 0);
  terrain.fix_internal_edge(cp, /*terrain_is_a=*/true);
  EXPECT_NEAR(cp.m_normalWorldOnB.x(), 0.0, 1e-15);
  EXPECT_NEAR(cp.m_normalWorldOnB.y(), 0.0, 1e-15);
  EXPECT_NEAR(cp.m_normalWorldOnB.z(), -1.0, 1e-15);   // still from the robot to the terrain
  EXPECT_NEAR(cp.m_distance1, -0.002, 1e-15);          // 2 mm deep, measured along the face
  EXPECT_NEAR(cp.m_positionWorldOnA.z(), 0.0, 1e-15);  // the point on the face above the robot's
  EXPECT_NEAR(cp.m_positionWorldOnA.x(), near_seam.x(), 1e-15);
  // The same contact with the terrain as body B: the normal points from the terrain up.
  btManifoldPoint flipped(near_seam - btVector3(0, 0, 0.002), near_seam,
                          -robot_contact(near_seam, 0).m_normalWorldOnB, -0.002);
  flipped.m_positionWorldOnA = near_seam - btVector3(0, 0, 0.002);
  flipped.m_positionWorldOnB = near_seam;
  flipped.m_index0 = -1;
  flipped.m_index1 = 0;
  terrain.fix_internal_edge(flipped, /*terrain_is_a=*/false);
  EXPECT_NEAR(flipped.m_normalWorldOnB.z(), 1.0, 1e-15);
  EXPECT_NEAR(flipped.m_distance1, -0.002, 1e-15);
}

TEST(TerrainCollision, ContactsAwayFromASmoothEdgeKeepTheirNormal) {
  EmptyWorld w;
  const TerrainCollision terrain(folded_square(0.0), 0.004, w.world);
  const TerrainCollision ridge(folded_square(-0.2), 0.004, w.world);
  const auto unchanged = [](const TerrainCollision& t, const btVector3& p, int triangle) {
    btManifoldPoint cp = robot_contact(p, triangle);
    const btVector3 before = cp.m_normalWorldOnB;
    t.fix_internal_edge(cp, true);
    return cp.m_normalWorldOnB == before && cp.m_distance1 == -0.002;
  };
  EXPECT_TRUE(unchanged(terrain, btVector3(0.8, 0.3, 0.0), 0));    // 21 cm from the seam
  EXPECT_TRUE(unchanged(terrain, btVector3(0.5, 0.003, 0.0), 0));  // at the border, not the seam
  // At a ridge the edge's normal is the physical one.
  EXPECT_TRUE(unchanged(ridge, btVector3(0.5035, 0.4965, 0.0), 0));
  // A triangle index that is not the mesh's (a convex part's own index): left alone.
  EXPECT_TRUE(unchanged(terrain, btVector3(0.5035, 0.4965, 0.0), 7));
  // A normal that already is the face's is not touched, even at the seam.
  btManifoldPoint straight(btVector3(0.5, 0.5, 0), btVector3(0.5, 0.5, -0.001), btVector3(0, 0, -1),
                           -0.001);
  straight.m_index0 = 0;
  terrain.fix_internal_edge(straight, true);
  EXPECT_EQ(straight.m_distance1, -0.001);
}

TEST(TerrainCollision, LoosePiecesAreBodiesAtTheirPoseAndEveryBodyLeavesTheWorldWithIt) {
  EmptyWorld w;
  terrain::TerrainMesh mesh = folded_square(0.0);
  terrain::LoosePiece cube;
  for (int i = 0; i < 8; ++i) {
    cube.vertices_P.push_back({i & 1 ? 0.1 : 0.0, i & 2 ? 0.1 : 0.0, i & 4 ? 0.1 : 0.0});
  }
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  cube.mass_kg = 2.0;
  cube.X_WP = core::Pose::Identity();
  cube.X_WP.translation() = core::Vec3(0.3, 0.4, 0.5);
  cube.X_WP.linear() = core::rot_z(0.7);
  mesh.loose_pieces = {cube};
  {
    const TerrainCollision terrain(mesh, 0.004, w.world);
    EXPECT_EQ(w.world.getNumCollisionObjects(), 2);  // the mesh and the cube
    ASSERT_EQ(terrain.loose_bodies().size(), 1u);
    EXPECT_NEAR(1.0 / terrain.loose_bodies()[0]->getInvMass(), 2.0, 1e-12);
    // The body sits at the cube's centre of mass; the piece's own frame comes back exactly.
    const core::Pose X = terrain.X_WP(0);
    EXPECT_LT((X.translation() - cube.X_WP.translation()).norm(), 1e-12);
    EXPECT_LT((X.linear() - cube.X_WP.linear()).norm(), 1e-12);
    const core::Vec3 centre = cube.X_WP * core::Vec3(0.05, 0.05, 0.05);
    EXPECT_LT((to_eigen(terrain.loose_bodies()[0]->getCenterOfMassPosition()) - centre).norm(),
              1e-12);
  }
  EXPECT_EQ(w.world.getNumCollisionObjects(), 0);
}

TEST(TerrainCollision, MeshesThatCannotBeCollidedAreRefused) {
  EmptyWorld w;
  EXPECT_THROW(TerrainCollision(terrain::TerrainMesh{}, 0.004, w.world), core::InputError);
  terrain::TerrainMesh bad_index = folded_square(0.0);
  bad_index.triangles.push_back({0, 1, 9});
  EXPECT_THROW(TerrainCollision(bad_index, 0.004, w.world), core::InputError);
  terrain::TerrainMesh all_solid = folded_square(0.0);
  all_solid.convex_solids = {{0, 2}};
  EXPECT_THROW(TerrainCollision(all_solid, 0.004, w.world), core::InputError);
  terrain::TerrainMesh solid_out_of_range = folded_square(0.0);
  solid_out_of_range.convex_solids = {{1, 5}};
  EXPECT_THROW(TerrainCollision(solid_out_of_range, 0.004, w.world), core::InputError);
  terrain::TerrainMesh massless = folded_square(0.0);
  massless.loose_pieces.push_back({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                   {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}},
                                   core::Pose::Identity(),
                                   0.0});
  EXPECT_THROW(TerrainCollision(massless, 0.004, w.world), core::InputError);
  EXPECT_EQ(w.world.getNumCollisionObjects(), 0);
}

}  // namespace
}  // namespace crawlbench::sim
