// The seams of belts made of convex pieces: found on hand-made pieces and on the crawler's,
// the surface normal given near them, and a crawler driving over a sharp ridge, whose every
// contact on the tracks' flat running surface keeps the belt's normal where it crosses a seam.
#include "sim/belt_seams.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim_fixture.hpp"

namespace crawlbench::sim {
namespace {

using core::Vec3;

std::vector<Vec3> box(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> p;
  for (int k = 0; k < 8; ++k) {
    p.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  return p;
}

TEST(BeltSeams, TheFacesOfABoxPointOutward) {
  const auto planes = hull_face_planes(box(Vec3(-1, -2, -3), Vec3(1, 2, 3)));
  ASSERT_EQ(planes.size(), 6u);
  for (const FacePlane& f : planes) {
    EXPECT_NEAR(f.n.norm(), 1.0, 1e-12);
    EXPECT_LT(f.distance(Vec3::Zero()), 0.0);  // the centre is inside every face
    // Each face passes through its extreme: |n| components pick the axis, d its half size.
    EXPECT_NEAR(-f.d, std::abs(f.n.x()) * 1 + std::abs(f.n.y()) * 2 + std::abs(f.n.z()) * 3, 1e-12);
  }
}

TEST(BeltSeams, TwoAbuttingBoxesShareOneSeam) {
  // A belt of two pieces meeting at x = 0, and a third box apart that meets neither.
  const auto seams = belt_seams({box(Vec3(-1, -0.5, -0.1), Vec3(0, 0.5, 0.1)),
                                 box(Vec3(0, -0.5, -0.1), Vec3(1, 0.5, 0.1)),
                                 box(Vec3(3, -0.5, -0.1), Vec3(4, 0.5, 0.1))});
  ASSERT_EQ(seams.size(), 3u);
  ASSERT_EQ(seams[0].seams.size(), 1u);
  EXPECT_TRUE(seams[0].seams[0].n.isApprox(Vec3::UnitX()));
  EXPECT_NEAR(seams[0].seams[0].d, 0.0, 1e-12);
  ASSERT_EQ(seams[1].seams.size(), 1u);
  EXPECT_TRUE(seams[1].seams[0].n.isApprox(-Vec3::UnitX()));
  EXPECT_TRUE(seams[2].seams.empty());
}

TEST(BeltSeams, NearASeamTheNormalLosesItsComponentAlongTheSeam) {
  const auto seams = belt_seams(
      {box(Vec3(-1, -0.5, -0.1), Vec3(0, 0.5, 0.1)), box(Vec3(0, -0.5, -0.1), Vec3(1, 0.5, 0.1))});
  // A terrain edge under the first piece's corner at the seam: GJK's normal tilted 30° toward
  // the seam face. The surface there is the bottom.
  const Vec3 tilted(std::sin(0.5), 0, -std::cos(0.5));
  const auto at_seam = belt_seam_normal(seams[0], Vec3(-0.002, 0.1, -0.1), tilted, 0.01);
  ASSERT_TRUE(at_seam.has_value());
  EXPECT_TRUE(at_seam->isApprox(-Vec3::UnitZ()));
  // On the edge the bottom shares with a side, any normal between theirs is physical: only the
  // seam's component goes.
  const Vec3 on_edge = Vec3(0.3, 0.6, -0.8).normalized();
  const auto at_edge = belt_seam_normal(seams[0], Vec3(-0.002, 0.5, -0.1), on_edge, 0.01);
  ASSERT_TRUE(at_edge.has_value());
  EXPECT_TRUE(at_edge->isApprox(Vec3(0, 0.6, -0.8)));
  // Already perpendicular to the seam, 2 cm from it, or along it: unchanged.
  EXPECT_FALSE(belt_seam_normal(seams[0], Vec3(-0.002, 0.5, -0.1), Vec3(0, 0.6, -0.8), 0.01));
  EXPECT_FALSE(belt_seam_normal(seams[0], Vec3(-0.02, 0.1, -0.1), tilted, 0.01).has_value());
  EXPECT_FALSE(belt_seam_normal(seams[0], Vec3(-0.002, 0.1, -0.1), Vec3::UnitX(), 0.01));
}

TEST(BeltSeams, TheCrawlersTracksHaveTwoSeamsAndItsFlippersOne) {
  const robot::RobotModel& model = testing::crawler();
  for (const robot::ResolvedBelt& belt : model.belts) {
    const robot::Link& link = model.links[static_cast<size_t>(belt.link)];
    std::vector<std::vector<Vec3>> pieces;
    for (int c : belt.collisions) {
      const robot::CollisionShape& shape = link.collisions[static_cast<size_t>(c)];
      std::vector<Vec3> points_L;
      for (const Vec3& p_S : shape.hull_points_S) points_L.push_back(shape.X_LS * p_S);
      pieces.push_back(points_L);
    }
    size_t seam_faces = 0;
    for (const BeltPieceSeams& piece : belt_seams(pieces)) {
      seam_faces += piece.seams.size();
      for (const FacePlane& seam : piece.seams) {
        // The cuts are planes across the belt's run: normals along the link's x.
        EXPECT_GT(std::abs(seam.n.x()), 0.9999) << link.name;
      }
    }
    EXPECT_EQ(seam_faces, pieces.size() == 3 ? 4u : 2u) << link.name;  // two faces per seam
  }
}

// The crawler drives at 0.1 m/s over a sharp ridge 2 cm high (slopes of 45°) with its flippers
// raised, so every part of its tracks' flat bottom passes over the ridge's crest, across both
// seams of each track. A contact on that flat bottom touches the crest (an edge) with the
// belt's face: its normal is the body's z. At the seams it is, within 1° (without the seams'
// normal: 433 loaded contacts there, up to 48° off, and 10 cm less progress). Elsewhere it
// was the flank's normal, 42° off, where a flank triangle's diagonal ends at the crest
// (TerrainCollision::fix_internal_edge gave the face normal on a crease); what remains is
// Bullet's: a persistent contact keeps the normal it was found with while the body pitches
// over the crest (5.3° measured).
struct RidgeCrossing {
  int at_seams = 0, elsewhere = 0;
  double worst_at_seams_deg = 0.0, worst_elsewhere_deg = 0.0, final_x_m = 0.0;
};

RidgeCrossing cross_ridge(const PhysicsConfig& config) {
  const terrain::TerrainMesh ridge =
      testing::profile({{-4.0, 0.0}, {0.50, 0.0}, {0.52, 0.02}, {0.54, 0.0}, {4.0, 0.0}});
  World world(testing::crawler(), ridge, config, testing::start_pose(-0.3), {1.0, 1.0, 1.0, 1.0});
  world.advance(0.3);
  world.set_velocity_command(0.1, 0.0);
  RidgeCrossing r;
  while (world.time_s() < 16.0) {
    world.step();
    const core::Pose X_RW = world.X_WR().inverse();
    const Vec3 z_W = world.X_WR().linear().col(2);
    for (const Contact& c : world.contacts()) {
      if (c.part != RobotPart::kMainBelt || c.normal_impulse_Ns <= 0.0) continue;
      const Vec3 p_R = X_RW * c.p_W;
      // The flat bottom between the pulleys (axes at x = ±0.225), 8 mm inside its chamfers
      // (where a chamfer meets the bottom both normals are right), on the crest.
      if (std::abs(p_R.x()) > 0.2 || std::abs(std::abs(p_R.y()) - 0.17) > 0.03) continue;
      if (std::abs(c.p_W.x() - 0.52) > 0.003 || c.p_W.z() < 0.017) continue;
      const double deg = core::rad_to_deg(std::acos(std::min(1.0, c.n_W.dot(z_W))));
      if (std::abs(std::abs(p_R.x()) - 0.075) < 0.005) {
        ++r.at_seams;
        r.worst_at_seams_deg = std::max(r.worst_at_seams_deg, deg);
      } else {
        ++r.elsewhere;
        r.worst_elsewhere_deg = std::max(r.worst_elsewhere_deg, deg);
      }
    }
  }
  r.final_x_m = world.X_WR().translation().x();
  std::printf(
      "ridge: loaded contacts on the flat bottom at the crest: %d at seams, worst %.2f "
      "deg off the body's z; %d elsewhere, worst %.2f deg; final x %.3f\n",
      r.at_seams, r.worst_at_seams_deg, r.elsewhere, r.worst_elsewhere_deg, r.final_x_m);
  return r;
}

TEST(BeltSeams, ATrackCrossingARidgeKeepsTheBeltsNormalAtItsSeamsAndOnTheCrest) {
  // Rigid contacts, whose points fall on the seams as the track passes the crest.
  PhysicsConfig rigid;
  rigid.contact_model = ContactModel::kRigid;
  const RidgeCrossing r = cross_ridge(rigid);
  EXPECT_GT(r.final_x_m, 0.75);  // the whole track has crossed the crest
  EXPECT_GT(r.at_seams, 0);
  EXPECT_LT(r.worst_at_seams_deg, 1.0);
  EXPECT_LT(r.worst_elsewhere_deg, 10.0);
  // Compliant contacts sink 0.1 mm and Bullet keeps other points: none within 5 mm of a seam
  // on the crest (measured), so only the rest is checked.
  const RidgeCrossing c = cross_ridge(PhysicsConfig{});
  EXPECT_GT(c.final_x_m, 0.75);
  EXPECT_GT(c.elsewhere, 0);
  EXPECT_LT(c.worst_at_seams_deg, 1.0);
  EXPECT_LT(c.worst_elsewhere_deg, 10.0);
}

}  // namespace
}  // namespace crawlbench::sim
