#include "control/kanazawa_equations.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace crawlbench::control {
namespace {

using core::deg_to_rad;
using core::rad_to_deg;
using perception::GridGeometry;
using perception::GridMap;
using perception::Layer;

GridMap table1_map() { return GridMap(GridGeometry(0.8, 0.4, 0.04)); }

/// Sets a layer to f(x, y) at the cell centres.
template <typename F>
void fill(GridMap& map, Layer layer, F f) {
  const GridGeometry& g = map.geometry();
  for (int i = 0; i < g.size_x(); ++i)
    for (int j = 0; j < g.size_y(); ++j) map.layer(layer)(i, j) = f(g.cell_x(i), g.cell_y(j));
}

// ---- Eq. 11 ----------------------------------------------------------------------------------

TEST(Eq11, StraightLineLimit) {
  const core::Vec2 d = predicted_displacement(0.2, 0.0, 0.05);
  EXPECT_DOUBLE_EQ(d.x(), 0.01);
  EXPECT_DOUBLE_EQ(d.y(), 0.0);
}

TEST(Eq11, TurningByHand) {
  // v/ω = 0.4 m; ω·Δt = 0.025 rad: [0.4 sin 0.025, 0.4 (1 − cos 0.025)].
  const core::Vec2 d = predicted_displacement(0.2, 0.5, 0.05);
  EXPECT_NEAR(d.x(), 0.0099989584, 1e-10);
  EXPECT_NEAR(d.y(), 0.0001249935, 1e-10);
  const core::Vec2 right = predicted_displacement(0.2, -0.5, 0.05);
  EXPECT_NEAR(right.y(), -0.0001249935, 1e-10);
}

TEST(Eq11, LimitIsContinuous) {
  // Just inside and just outside the Taylor branch (|ω·Δt| = 1e-4): both agree with the
  // closed form of Eq. 11 (whose 1 − cos loses digits there, hence 1e-13).
  for (double omega : {0.00199, 0.00201, -0.00199}) {
    const core::Vec2 d = predicted_displacement(0.2, omega, 0.05);
    const double a = omega * 0.05;
    EXPECT_NEAR(d.x(), 0.2 / omega * std::sin(a), 1e-15);
    EXPECT_NEAR(d.y(), 0.2 / omega * (1 - std::cos(a)), 1e-13);
  }
}

// ---- Eqs. 12-14 ------------------------------------------------------------------------------

TEST(Eq12To14, ReferencePointsOnAPlaneByHand) {
  GridMap map = table1_map();
  // h_ref = 0.1 x + 0.05 y is linear, so bilinear reads are exact.
  fill(map, Layer::kReference, [](double x, double y) { return 0.1 * x + 0.05 * y; });
  fill(map, Layer::kGauss2, [](double x, double) { return 0.2 * x; });
  const Kinematics k;
  // Pitched 60° nose up: the 0.01 m step forward moves the centre 0.005 m along B's x.
  const ReferencePoints r = reference_points(map, {0.2, 0.0}, 0.05, 0.0, deg_to_rad(-60), k);
  EXPECT_NEAR(r.center_B.x(), 0.005, 1e-12);
  EXPECT_NEAR(r.center_B.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.center_B.z(), 0.0005, 1e-12);  // Eq. 14
  EXPECT_NEAR(r.front_B.x(), 0.230, 1e-12);
  EXPECT_NEAR(r.h_ref_front, 0.0230, 1e-12);
  EXPECT_NEAR(r.h_ref_back, -0.0220, 1e-12);
  EXPECT_NEAR(r.h_ref_left, 0.0005 + 0.01125, 1e-12);
  EXPECT_NEAR(r.h_ref_right, 0.0005 - 0.01125, 1e-12);
  EXPECT_NEAR(r.h_gau2_front, 0.046, 1e-12);
  EXPECT_EQ(r.missing_reads, 0);
}

TEST(Eq12To14, MissingDataReadsAsTheRobotsHeight) {
  const GridMap map = table1_map();  // no data anywhere
  const ReferencePoints r = reference_points(map, {0.2, 0.0}, 0.05, 0.0, 0.0, Kinematics{});
  EXPECT_EQ(r.center_B.z(), 0.0);
  EXPECT_EQ(r.missing_reads, 9);
}

// ---- Eqs. 16-17 ------------------------------------------------------------------------------

TEST(Eq16, PitchFromTheHigherEnd) {
  // Flat: 0. A 0.2 m step ahead of the front point: nose up by atan(0.2/0.225) = 41.63°.
  EXPECT_EQ(traversing_pitch(0.0, 0.0, 0.45), 0.0);
  EXPECT_NEAR(rad_to_deg(traversing_pitch(0.2, 0.0, 0.45)), -41.6335, 1e-4);
  // Descending: the front is lower, the back level with the robot: keep level.
  EXPECT_EQ(traversing_pitch(-0.3, 0.0, 0.45), 0.0);
  // The back above the robot (the centre has gone over the edge): nose down atan(0.1/0.225).
  EXPECT_NEAR(rad_to_deg(traversing_pitch(-0.3, 0.1, 0.45)), 23.9625, 1e-4);
}

TEST(Eq16, BeforeAStepOfKnownHeightOnAMap) {
  // h_ref = 0.15 m from x = 0.2 m on (cell centres), 0 before: the front point (0.235 m,
  // between the centres 0.20 and 0.24) reads 0.15, the back 0: θ' = −atan(0.15/0.225).
  GridMap map = table1_map();
  fill(map, Layer::kReference, [](double x, double) { return x >= 0.2 - 1e-9 ? 0.15 : 0.0; });
  fill(map, Layer::kGauss2, [](double, double) { return 0.0; });
  const ReferencePoints r = reference_points(map, {0.2, 0.0}, 0.05, 0.0, 0.0, Kinematics{});
  EXPECT_NEAR(r.h_ref_front, 0.15, 1e-12);
  const double pitch = traversing_pitch(r.h_ref_front, r.h_ref_back, 0.45);
  EXPECT_NEAR(rad_to_deg(pitch), -33.6901, 1e-4);
  // Eq. 17 with that pitch and φ' = 0: 0.25 · 0.225 · sin(33.69°) = 0.031201 m.
  EXPECT_NEAR(traversing_height_offset(pitch, 0.0, Kinematics{}, PoseControlParams{}), 0.031201,
              1e-6);
}

TEST(Eq17, HeightOffsetByHand) {
  // 0.25·0.225·sin 30° + 1.0·0.225·sin 10° = 0.028125 + 0.039071.
  EXPECT_NEAR(
      traversing_height_offset(deg_to_rad(-30), deg_to_rad(10), Kinematics{}, PoseControlParams{}),
      0.067196, 1e-6);
}

// ---- Eqs. 18-21 ------------------------------------------------------------------------------

TEST(Eq18To21, SmallerOfClearanceAndGradient) {
  GridMap map = table1_map();
  fill(map, Layer::kReference, [](double x, double y) { return 0.5 * x + 0.1 * y; });
  fill(map, Layer::kGauss2, [](double x, double y) { return 0.3 * x + 0.4 * y; });
  const Kinematics k;
  const PoseControlParams p;
  const ReferencePoints r = reference_points(map, {0.0, 0.0}, 0.05, 0.0, 0.0, k);
  const DrivingAngles a = driving_angles(map, r, k, p);
  EXPECT_NEAR(rad_to_deg(a.pitch_clearance_rad), -16.6992, 1e-4);  // −atan(0.3), Eq. 18
  EXPECT_NEAR(rad_to_deg(a.pitch_ref_rad), -26.5651, 1e-4);        // −atan(0.5)
  EXPECT_NEAR(rad_to_deg(a.roll_clearance_rad), 21.8014, 1e-4);    // atan(0.4), Eq. 19
  EXPECT_NEAR(rad_to_deg(a.roll_ref_rad), 5.7106, 1e-4);           // atan(0.1)
  EXPECT_DOUBLE_EQ(a.pitch_rad, a.pitch_clearance_rad);            // Eq. 20
  EXPECT_DOUBLE_EQ(a.roll_rad, a.roll_ref_rad);                    // Eq. 21
}

TEST(Eq22, Smoothing) { EXPECT_NEAR(smooth(1.0, 0.5, 0.1), 0.55, 1e-15); }

// ---- Algorithm 1 -----------------------------------------------------------------------------

FlipperArray search_all(const GridMap& map, const FlipperPoseInB& pose,
                        const PoseControlParams& p = PoseControlParams{}) {
  FlipperArray out{};
  for (Flipper f : kFlippers) {
    out[static_cast<int>(f)] =
        rad_to_deg(search_flipper(map, pose, f, Kinematics{}, p).joint_angle_rad);
  }
  return out;
}

PoseControlParams paper_search() {
  PoseControlParams p;
  p.search_min_length_m = 0.0;  // l' down to r_p as printed
  return p;
}

TEST(Algorithm1, FlatGroundAllFourAtZero) {
  GridMap map = table1_map();
  fill(map, Layer::kMedian, [](double, double) { return 0.0; });
  for (const PoseControlParams& p : {PoseControlParams{}, paper_search()}) {
    const FlipperArray a = search_all(map, FlipperPoseInB{}, p);
    for (double angle : a) EXPECT_NEAR(angle, 0.0, 1e-9);
  }
}

TEST(Algorithm1, NoToleranceFlatGroundIsStillZeroButMillimetresFlipIt) {
  GridMap map = table1_map();
  PoseControlParams p;
  p.contact_tolerance_m = 0.0;
  fill(map, Layer::kMedian, [](double, double) { return 0.0; });
  EXPECT_NEAR(search_all(map, FlipperPoseInB{}, p)[0], 0.0, 1e-9);
  // 1 mm of map noise below the pulleys: without the tolerance the flipper drops to −5°.
  fill(map, Layer::kMedian, [](double, double) { return -0.001; });
  EXPECT_NEAR(search_all(map, FlipperPoseInB{}, p)[0], -5.0, 1e-9);
  EXPECT_NEAR(search_all(map, FlipperPoseInB{})[0], 0.0, 1e-9);
}

// A 0.25 m (dilated) step whose cells start at x = 0.40 (so from x = 0.38 on). Front joint at
// x = 0.225, z = 0. At θ = 55°, l' = 0.29: x = 0.225 + 0.29 cos 55° = 0.391 (on the step) and
// z = 0.29 sin 55° = 0.238 ≤ 0.25: contact. At 60° reaching x = 0.38 needs l' ≥ 0.31 > l_f,
// and near the joint the link is far above the ground (z ≥ 0.09·sin 60° = 0.078). So 55°.
TEST(Algorithm1, BeforeAStepTheFrontFlippersRiseToTheEdge) {
  GridMap map = table1_map();
  fill(map, Layer::kMedian, [](double x, double) { return x >= 0.40 - 1e-9 ? 0.25 : 0.0; });
  for (const PoseControlParams& p : {PoseControlParams{}, paper_search()}) {
    const FlipperArray a = search_all(map, FlipperPoseInB{}, p);
    EXPECT_NEAR(a[0], 55.0, 1e-9);  // LF
    EXPECT_NEAR(a[2], 55.0, 1e-9);  // RF
    EXPECT_NEAR(a[1], 0.0, 1e-9);   // LB
    EXPECT_NEAR(a[3], 0.0, 1e-9);   // RB
  }
}

// Ground drops by 0.12 m from x = 0.30 on (cells from 0.32). A front point touches beyond the
// edge when z = l' sin θ ≤ −0.115: at θ = −25°, l' = 0.29 gives −0.1226 (x = 0.488). At −20°
// the lowest point is −0.0992, and the link never reaches back before x = 0.30 with l' ≥ 0.09
// (0.09 cos 20° = 0.085 > 0.075). So the front flippers lower to −25°.
TEST(Algorithm1, OverADropTheFrontFlippersLower) {
  GridMap map = table1_map();
  fill(map, Layer::kMedian, [](double x, double) { return x >= 0.32 - 1e-9 ? -0.12 : 0.0; });
  for (const PoseControlParams& p : {PoseControlParams{}, paper_search()}) {
    const FlipperArray a = search_all(map, FlipperPoseInB{}, p);
    EXPECT_NEAR(a[0], -25.0, 1e-9);
    EXPECT_NEAR(a[2], -25.0, 1e-9);
    EXPECT_NEAR(a[1], 0.0, 1e-9);
  }
  // A drop deeper than the flipper reaches: no contact, the flipper goes to its lowest (−70°).
  fill(map, Layer::kMedian, [](double x, double) { return x >= 0.28 - 1e-9 ? -0.5 : 0.0; });
  const FlipperSearchResult r =
      search_flipper(map, FlipperPoseInB{}, Flipper::kLF, Kinematics{}, PoseControlParams{});
  EXPECT_FALSE(r.contact);
  EXPECT_NEAR(rad_to_deg(r.joint_angle_rad), -70.0, 1e-9);
}

// The sign conventions: body pitched 10° nose down, centre 0.05 m above flat (dilated) ground.
// Front joint: z = 0.05 − 0.225 sin 10° = 0.0109; it touches at −5° from B's horizontal
// (0.29 sin 5° = 0.0253 ≥ 0.0109 − 0.005), i.e. joint angle −5° + 10° = +5°. Rear joint:
// z = 0.0891; it needs 0.29 sin θ ≤ −0.0841 → θ = −20° from B, joint −20° − 10° = −30°.
TEST(Algorithm1, PitchedBodyUsesOppositePitchSignsFrontAndRear) {
  GridMap map = table1_map();
  fill(map, Layer::kMedian, [](double, double) { return 0.0; });
  FlipperPoseInB pose;
  pose.pitch_rad = deg_to_rad(10);
  pose.R_BR = core::rot_y(pose.pitch_rad);
  pose.p_B = core::Vec3(0, 0, 0.05);
  const FlipperArray a = search_all(map, pose);
  EXPECT_NEAR(a[0], 5.0, 1e-9);
  EXPECT_NEAR(a[2], 5.0, 1e-9);
  EXPECT_NEAR(a[1], -30.0, 1e-9);
  EXPECT_NEAR(a[3], -30.0, 1e-9);
}

// The yaw of T_{R→B} while turning: a step along +y (cells from y = 0.36). Turned 90° left,
// the front flippers (both at y = 0.225 in B) point along +y and rise: at 60°, l' = 0.29
// reaches y = 0.37 at z = 0.251 ≤ 0.255; at 65° reaching y = 0.34 needs l' ≥ 0.272 and then
// z ≥ 0.262. Not turned, no flipper meets the step.
TEST(Algorithm1, YawTurnsTheFlippersWithTheRobot) {
  GridMap map = table1_map();
  fill(map, Layer::kMedian, [](double, double y) { return y >= 0.36 - 1e-9 ? 0.25 : 0.0; });
  FlipperPoseInB turned;
  turned.R_BR = core::rot_z(deg_to_rad(90));
  const FlipperArray a = search_all(map, turned);
  EXPECT_NEAR(a[0], 60.0, 1e-9);
  EXPECT_NEAR(a[2], 60.0, 1e-9);
  EXPECT_NEAR(a[1], 0.0, 1e-9);
  EXPECT_NEAR(a[3], 0.0, 1e-9);
  for (double angle : search_all(map, FlipperPoseInB{})) EXPECT_NEAR(angle, 0.0, 1e-9);
}

// Skipping the points near the joint (deviation): with the joint 10 cm inside the dilated
// terrain (x in [0.18, 0.30)), the paper's search touches at 70° already with l' = 0.09
// (z = 0.085 ≤ 0.105) and the flipper jumps to its upper bound. With l' ≥ 0.15 a point over
// the patch needs l' cos θ < 0.075, so θ > 60° and z > 0.13: the first touch is on the flat
// ground beyond, at 0°.
TEST(Algorithm1, JointInsideTheTerrainJumpsUpUnlessNearPointsAreSkipped) {
  GridMap map = table1_map();
  fill(map, Layer::kMedian,
       [](double x, double) { return x >= 0.20 - 1e-9 && x <= 0.28 + 1e-9 ? 0.10 : 0.0; });
  const FlipperArray paper = search_all(map, FlipperPoseInB{}, paper_search());
  EXPECT_NEAR(paper[0], 70.0, 1e-9);
  const FlipperArray skipped = search_all(map, FlipperPoseInB{});
  EXPECT_NEAR(skipped[0], 0.0, 1e-9);
}

}  // namespace
}  // namespace crawlbench::control
