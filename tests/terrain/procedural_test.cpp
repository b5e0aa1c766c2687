// Geometry of the procedural types: exact heights at sample points and the shape parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh_checks.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::terrain {
namespace {

TerrainMesh generate(const char* yaml, uint64_t seed = 1) {
  const TerrainSpec spec = core::read_config_string(yaml, "case.yaml", read_terrain_spec);
  core::Rng rng(seed);
  return generate_terrain(spec, rng);
}

// The x where the surface along y first rises above `threshold` (bisection on [x0, x1]).
// The oracle counts points up to 1e-9 m outside a triangle as inside (so shared edges are never
// lost), so an edge found this way lies within kEdge of the true one.
constexpr double kEdge = 2e-9;
double edge_x(const HeightOracle& oracle, double y, double x0, double x1, double threshold) {
  for (int k = 0; k < 60; ++k) {
    const double m = 0.5 * (x0 + x1);
    (oracle.height_at(m, y) > threshold ? x1 : x0) = m;
  }
  return 0.5 * (x0 + x1);
}

TEST(Stairs, RiserAt45DegreesGivesEqualTreadsAndExactHeights) {
  // The paper's stairs: 0.20 m risers at 45 deg.
  const TerrainSpec spec = core::read_config_string(
      "type: stairs\nriser_m: 0.20\ninclination_deg: 45\ncount: 6\ndistance_m: 1.5\n"
      "landing_m: 1.2\n",
      "stairs.yaml", read_terrain_spec);
  const StairsSpec& stairs = std::get<StairsSpec>(spec);
  EXPECT_NEAR(stairs.tread_m, 0.20, 1e-12);
  core::Rng rng(1);
  const TerrainMesh mesh = generate_terrain(spec, rng);
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(0.0, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(oracle.height_at(1.499, 0.5), 0.0, 1e-12);
  for (int k = 1; k <= 6; ++k) {
    const double front = 1.5 + (k - 1) * 0.20;
    for (double y : {-1.5, 0.0, 1.9}) {
      EXPECT_NEAR(oracle.height_at(front + 0.001, y), 0.20 * k, 1e-12) << k;
      EXPECT_NEAR(oracle.height_at(front + 0.10, y), 0.20 * k, 1e-12) << k;
      EXPECT_NEAR(oracle.height_at(front - 0.001, y), 0.20 * (k - 1), 1e-12) << k;
    }
    // Each riser rises 0.20 m over no run: a vertical face at the front edge.
    EXPECT_NEAR(edge_x(oracle, 0.3, front - 0.1, front + 0.1, 0.20 * k - 0.1), front, kEdge);
  }
  // The top landing, and the flight's inclination from first to last nosing edge.
  EXPECT_NEAR(oracle.height_at(1.5 + 5 * 0.2 + 1.0, 0.0), 1.20, 1e-12);
  EXPECT_NEAR(std::atan2(5 * 0.20, 5 * 0.20), core::kPi / 4, 1e-12);
  EXPECT_NEAR(mesh.course_length_m, 1.5 + 5 * 0.2 + 1.2, 1e-12);
}

TEST(Stairs, DownAndNosing) {
  const TerrainMesh mesh = generate(
      "type: stairs\ndirection: down\nriser_m: 0.15\ntread_m: 0.3\ncount: 4\ndistance_m: 1\n"
      "nosing_m: 0.03\n");
  HeightOracle oracle(mesh);
  // Raised so the foot is at z = 0: the robot starts 0.6 m up.
  EXPECT_NEAR(oracle.height_at(0.0, 0.0), 0.60, 1e-12);
  for (int k = 1; k <= 4; ++k) {
    const double edge = 1.0 + (k - 1) * 0.3;
    // The nosing of the tread above sticks out 3 cm past the riser, in the travel direction.
    EXPECT_NEAR(oracle.height_at(edge + 0.02, 0.0), 0.60 - 0.15 * (k - 1), 1e-12) << k;
    EXPECT_NEAR(oracle.height_at(edge + 0.05, 0.0), 0.60 - 0.15 * k, 1e-12) << k;
  }
  EXPECT_NEAR(oracle.height_at(mesh.course_length_m + 1.0, 0.0), 0.0, 1e-12);
}

TEST(Step, UpBlockIsLongEnoughToDriveOffItsFarSide) {
  const TerrainMesh mesh = generate("type: step\nheight_m: 0.40\ndistance_m: 1.5\nlength_m: 2.0\n");
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(1.49, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(oracle.height_at(1.51, 0.0), 0.40, 1e-12);
  EXPECT_NEAR(oracle.height_at(3.49, 0.3), 0.40, 1e-12);
  EXPECT_NEAR(oracle.height_at(3.51, 0.3), 0.0, 1e-12);  // the far side drops back to ground
  EXPECT_NEAR(edge_x(oracle, 0.0, 1.0, 2.0, 0.2), 1.5, kEdge);
  EXPECT_NEAR(mesh.course_length_m, 3.5, 1e-12);
  EXPECT_NEAR(oracle.height_at(mesh.course_length_m + 2.9, 0.0), 0.0, 1e-12);
}

TEST(Step, ObliqueEdgeAt45DegreesMeetsTheRightSideFirst) {
  const TerrainMesh mesh = generate("type: step\nheight_m: 0.30\ndistance_m: 2.0\nyaw_deg: -45\n");
  HeightOracle oracle(mesh);
  // Edge points along several lines parallel to the path.
  std::vector<double> ys = {-1.0, -0.5, 0.0, 0.5, 1.0};
  std::vector<double> xs;
  for (double y : ys) xs.push_back(edge_x(oracle, y, 0.0, 3.9, 0.15));
  for (size_t k = 0; k + 1 < ys.size(); ++k) {
    const double angle = std::atan2(ys[k + 1] - ys[k], xs[k + 1] - xs[k]);
    EXPECT_NEAR(core::rad_to_deg(angle), 45.0, 1e-6);  // the edge runs at 45 deg to the path
  }
  EXPECT_NEAR(xs[2], 2.0, kEdge);
  // The right side (-y) meets it first.
  EXPECT_LT(edge_x(oracle, -0.23, 0.0, 3.9, 0.15), edge_x(oracle, 0.23, 0.0, 3.9, 0.15));
  // Across the edge (along its normal), the block is length_m deep.
  const core::Vec2 n(std::cos(-core::kPi / 4), std::sin(-core::kPi / 4));
  const core::Vec2 p = core::Vec2(2.0, 0.0) + 1.99 * n;
  const core::Vec2 q = core::Vec2(2.0, 0.0) + 2.01 * n;
  EXPECT_NEAR(oracle.height_at(p.x(), p.y()), 0.30, 1e-12);
  EXPECT_NEAR(oracle.height_at(q.x(), q.y()), 0.0, 1e-12);
}

TEST(Step, DownStartsOnTop) {
  const TerrainMesh mesh = generate("type: step\nheight_m: 0.25\ndirection: down\n");
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(0.0, 0.0), 0.25, 1e-12);
  EXPECT_NEAR(oracle.height_at(-2.5, 0.0), 0.25, 1e-12);
  EXPECT_NEAR(oracle.height_at(1.49, 0.0), 0.25, 1e-12);
  EXPECT_NEAR(oracle.height_at(1.51, 0.0), 0.0, 1e-12);
}

TEST(Slope, PitchAndCrossSlope) {
  const TerrainMesh mesh = generate(
      "type: slope\ndistance_m: 1\nlength_m: 3\ninclination_deg: 20\ncross_slope_deg: 10\n"
      "transition_m: 0.5\n");
  HeightOracle oracle(mesh);
  const double t20 = std::tan(core::deg_to_rad(20));
  const double t10 = std::tan(core::deg_to_rad(10));
  const double lift = 2.0 * t10;  // the cross slope dips 2 m x tan(10 deg) below the entry
  for (double x : {1.6, 2.5, 3.4}) {
    for (double y : {-1.0, 0.0, 0.5}) {
      EXPECT_NEAR(oracle.height_at(x, y), lift + t20 * (x - 1.5) + t10 * y, 1e-9) << x << y;
    }
  }
  EXPECT_NEAR(oracle.height_at(0.5, 1.0), lift, 1e-12);
  EXPECT_NEAR(oracle.height_at(mesh.course_length_m + 1.0, 1.0), lift + 3 * t20, 1e-9);
}

TEST(Gap, TrenchIsDepthBelowBothSides) {
  const TerrainMesh mesh =
      generate("type: gap\ndistance_m: 1.5\ngap_m: 0.3\ndepth_m: 0.5\nfar_length_m: 2\n");
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(1.4, 0.0), 0.5, 1e-12);
  EXPECT_NEAR(oracle.height_at(1.65, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(oracle.height_at(1.9, 0.0), 0.5, 1e-12);
  EXPECT_NEAR(oracle.height_at(5.0, 0.0), 0.5, 1e-12);
}

TEST(Rails, HeightAngleAndSpacing) {
  const TerrainMesh mesh = generate(
      "type: rails\ndistance_m: 1.5\nheight_m: 0.1\nrail_width_m: 0.08\nangle_deg: 60\n"
      "count: 2\nspacing_m: 1.0\n");
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(1.5, 0.0), 0.1, 1e-12);
  EXPECT_NEAR(oracle.height_at(2.5, 0.0), 0.1, 1e-12);
  EXPECT_NEAR(oracle.height_at(2.0, 0.0), 0.0, 1e-12);
  // The rail runs at 60 deg to the path: its centre line through (1.5, 0) along (cos, sin) 60.
  const double c = std::cos(core::deg_to_rad(60)), s = std::sin(core::deg_to_rad(60));
  EXPECT_NEAR(oracle.height_at(1.5 + 1.0 * c, 1.0 * s), 0.1, 1e-12);
  EXPECT_NEAR(oracle.height_at(1.5 + 1.0 * c + 0.05 * s, 1.0 * s - 0.05 * c), 0.0, 1e-12);
}

TEST(Stepfield, IntegerUnitHeightsAndLayouts) {
  for (const char* layout : {"flat", "hill", "diagonal_hill"}) {
    const std::string yaml = std::string("type: stepfield\nlayout: ") + layout +
                             "\nunit_m: 0.15\nheight_unit_m: 0.1\ncolumns: 9\nrows: 9\n"
                             "max_units: 4\ndistance_m: 1\n";
    const TerrainMesh mesh = generate(yaml.c_str(), 7);
    HeightOracle oracle(mesh);
    const auto post = [&](int i, int j) {
      return oracle.height_at(1.0 + (i + 0.5) * 0.15, -0.675 + (j + 0.5) * 0.15);
    };
    int highest = 0;
    for (int j = 0; j < 9; ++j) {
      for (int i = 0; i < 9; ++i) {
        const double units = post(i, j) / 0.1;
        EXPECT_NEAR(units, std::round(units), 1e-9);
        EXPECT_GE(std::lround(units), 1);
        EXPECT_LE(std::lround(units), 4);
        highest = std::max(highest, static_cast<int>(std::lround(units)));
        // Symmetric: the same field from the other end.
        EXPECT_NEAR(post(i, j), post(8 - i, 8 - j), 1e-12) << layout;
      }
    }
    EXPECT_EQ(highest, 4) << layout;
    if (std::string(layout) == "hill") {
      EXPECT_NEAR(post(4, 4), 0.4, 1e-12);
      EXPECT_NEAR(post(0, 0), 0.1, 1e-12);
    }
    if (std::string(layout) == "diagonal_hill") {
      EXPECT_NEAR(post(0, 0), 0.4, 1e-12);
      EXPECT_NEAR(post(8, 0), 0.1, 1e-12);
    }
  }
}

TEST(CrossingRamps, FifteenDegreePitchAndRollWedges) {
  const TerrainMesh mesh =
      generate("type: crossing_ramps\ncell_m: 0.6\ncolumns: 4\nrows: 2\ndistance_m: 1\n");
  HeightOracle oracle(mesh);
  const double t = std::tan(core::deg_to_rad(15));
  // Cell (0, 0) is a pitch ramp rising along +x; cell (1, 0) a roll ramp rising towards -y.
  const double y0 = -0.6;
  EXPECT_NEAR(oracle.height_at(1.0 + 0.3, y0 + 0.3) - oracle.height_at(1.0 + 0.1, y0 + 0.3),
              0.2 * t, 1e-9);
  EXPECT_NEAR(oracle.height_at(1.6 + 0.3, y0 + 0.2) - oracle.height_at(1.6 + 0.3, y0 + 0.4),
              0.2 * t, 1e-9);
  // Cell (1, 1) is a pitch ramp again, rising along -x (the directions alternate).
  EXPECT_NEAR(oracle.height_at(1.6 + 0.1, 0.3) - oracle.height_at(1.6 + 0.3, 0.3), 0.2 * t, 1e-9);
  EXPECT_NEAR(oracle.height_at(1.0 + 0.599, y0 + 0.3), 0.599 * t, 1e-9);
}

TEST(RandomHeightfield, WithinAmplitudeZeroAtBorderSeedDependent) {
  for (const char* noise : {"uniform", "smooth"}) {
    const std::string yaml = std::string("type: random_heightfield\nnoise: ") + noise +
                             "\namplitude_m: 0.08\nlength_m: 3\nfield_width_m: 2\ncell_m: 0.05\n"
                             "distance_m: 1\n";
    const TerrainMesh a = generate(yaml.c_str(), 1);
    const TerrainMesh b = generate(yaml.c_str(), 2);
    HeightOracle oa(a);
    HeightOracle ob(b);
    core::Rng rng(5);
    double top = 0.0;
    int differ = 0;
    for (int k = 0; k < 2000; ++k) {
      const double x = rng.uniform(1.0, 4.0);
      const double y = rng.uniform(-1.0, 1.0);
      const double h = oa.height_at(x, y);
      EXPECT_GE(h, -1e-12);
      EXPECT_LE(h, 0.08 + 1e-12);
      top = std::max(top, h);
      differ += std::abs(h - ob.height_at(x, y)) > 1e-6;
    }
    EXPECT_GT(top, 0.04) << noise;
    EXPECT_GT(differ, 1000) << noise;
    EXPECT_NEAR(oa.height_at(1.0, 0.3), 0.0, 1e-12);
    EXPECT_NEAR(oa.height_at(2.0, 1.0), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace crawlbench::terrain
