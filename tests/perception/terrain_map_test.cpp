#include "perception/terrain_map.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "core/rng.hpp"
#include "synthetic_terrain.hpp"

namespace crawlbench::perception {
namespace {

using core::Vec3;

TEST(DilationKernel, Equation6GivesTable1Kernels) {
  // k_dx = (l_b/2 + l_f)/α = 12.875 -> 13, k_dy = (w_b/2 + w_f)/α = 7.9 -> 9 (next odd).
  EXPECT_EQ(dilation_kernel_cells(0.225 + 0.29, 0.04), 13);
  EXPECT_EQ(dilation_kernel_cells(0.225 + 0.091, 0.04), 9);
  EXPECT_EQ(dilation_kernel_cells(0.12, 0.04), 3);
}

TEST(GridMapParams, ReaderRejectsEvenKernelsAndChecksRanges) {
  const auto read = [](const std::string& text) {
    return core::read_config_string(text, "t.yaml", read_grid_map_params);
  };
  EXPECT_EQ(read("median_kernel: 5\n").median_kernel, 5);
  EXPECT_THROW(read("median_kernel: 4\n"), core::ConfigError);
  EXPECT_THROW(read("resolution_m: 0\n"), core::ConfigError);
  EXPECT_THROW(read("voxel_size_m: -0.1\n"), core::ConfigError);
  EXPECT_TRUE(read("median_kernel: 3\n").edges_need_observed_window);
  EXPECT_FALSE(read("edges_need_observed_window: false\n").edges_need_observed_window);
  EXPECT_THROW(read("edges_need_observed_window: 3\n"), core::ConfigError);
}

// The robot (pulley axes at z = r_p) on flat ground 0.5 m before a 0.2 m step.
GridMap step_map(double edge_x, double height) {
  const auto step = [=](double x, double) { return x >= edge_x ? height : 0.0; };
  const core::Pose X_WR = core::make_pose(Vec3(0, 0, 0.082), 0, 0, 0);
  return build_map(test::height_field_cloud(step, X_WR), 0, 0, Vec3::Zero(), DilationShape{},
                   GridMapParams{});
}

TEST(BuildMap, FlatGroundReadsZeroEverywhere) {
  const GridMap map = step_map(10.0, 0.2);  // no step within reach
  for (Layer layer : {Layer::kElevation, Layer::kMedian, Layer::kGauss1, Layer::kGauss2,
                      Layer::kDilated, Layer::kReference}) {
    EXPECT_NEAR(map.layer(layer).abs().maxCoeff(), 0.0, 1e-9) << layer_name(layer);
  }
  EXPECT_EQ(map.layer(Layer::kEdgeMask).maxCoeff(), 0.0);
  EXPECT_EQ(map.layer(Layer::kTraversalMask).maxCoeff(), 0.0);
  EXPECT_TRUE(std::isinf(map.layer(Layer::kMaskedDilation).maxCoeff()));
}

TEST(BuildMap, StepLayersBehaveAsInFigure5) {
  const double edge = 0.5, height = 0.2;
  const GridMap map = step_map(edge, height);
  // h_elev: the dilated step top reads the step height; the ground reads 0; in front of the
  // riser the cylinder of Eq. 1 raises the ground for r_p (8.2 cm) + half a cell.
  EXPECT_NEAR(*map.at(Layer::kElevation, 0.2, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(*map.at(Layer::kElevation, 0.7, 0.0), height, 1e-9);
  EXPECT_NEAR(*map.at(Layer::kElevation, 0.52, 0.0), height, 1e-9);  // cell [0.50, 0.54]
  // Cell [0.46, 0.50] touches the riser: the full height but for the few millimetres the
  // 13 mm sampling and the voxel centroids move the riser's top corner.
  EXPECT_NEAR(*map.at(Layer::kElevation, 0.48, 0.0), height, 0.005);
  EXPECT_GT(*map.at(Layer::kElevation, 0.44, 0.0), 0.1);          // 0.02–0.06 from riser
  EXPECT_NEAR(*map.at(Layer::kElevation, 0.36, 0.0), 0.0, 1e-9);  // 0.12 from the riser
  // The edge mask (Eq. 4) marks the top of the step near its edge, not the ground before it.
  EXPECT_EQ(*map.at(Layer::kEdgeMask, 0.52, 0.0), 1.0);
  EXPECT_EQ(*map.at(Layer::kEdgeMask, 0.2, 0.0), 0.0);
  // Eq. 5/7: the dilation spreads the top height ±6 cells ahead of the masked cells.
  EXPECT_NEAR(*map.at(Layer::kDilated, 0.32, 0.0), height, 1e-9);
  EXPECT_NEAR(*map.at(Layer::kDilated, 0.0, 0.0), 0.0, 1e-9);
  // Eq. 8: the reference rises smoothly before the step; Eq. 10 marks where it departs from
  // h_med by more than 5 cm, which includes the ground just before the step.
  const double r_far = *map.at(Layer::kReference, -0.3, 0.0);
  const double r_near = *map.at(Layer::kReference, 0.2, 0.0);
  EXPECT_LT(r_far, r_near);
  EXPECT_GT(r_near, 0.05);
  EXPECT_EQ(*map.at(Layer::kTraversalMask, 0.2, 0.0), 1.0);
  EXPECT_EQ(*map.at(Layer::kTraversalMask, -0.7, 0.0), 0.0);
}

// A 45 deg slope seen only up to x = 0.4 m (as the flight of a stair seen from below its
// landing): a uniform slope has no edge, and neither has the end of what was seen.
TEST(BuildMap, TheEndOfTheDataIsNotAnEdge) {
  const auto slope = [](double x, double) { return x; };
  const core::Pose X_WR = core::make_pose(Vec3(0, 0, 0.082), 0, 0, 0);
  core::PointCloud seen;
  for (const Vec3& p : test::height_field_cloud(slope, X_WR).points_R) {
    if (p.x() < 0.4) seen.points_R.push_back(p);
  }
  GridMapParams params;
  const GridMap map = build_map(seen, 0, 0, Vec3::Zero(), DilationShape{}, params);
  ASSERT_FALSE(map.at(Layer::kElevation, 0.6, 0.0).has_value());  // unobserved
  // Far from the unobserved cells the slope reads as no edge at all.
  EXPECT_EQ(*map.at(Layer::kEdgeMask, -0.1, 0.0), 0.0);
  EXPECT_NEAR(*map.at(Layer::kGaussDiff, -0.1, 0.0), 0.0, 0.01);
  // Eq. 1's cylinders give data up to the cell [0.46, 0.50]; within h_gau1's window (7 cells)
  // of the first unobserved one: no h_d_gau, no edge.
  ASSERT_TRUE(map.at(Layer::kElevation, 0.48, 0.0).has_value());
  ASSERT_FALSE(map.at(Layer::kElevation, 0.52, 0.0).has_value());
  EXPECT_TRUE(map.at(Layer::kGaussDiff, 0.20, 0.0).has_value());
  for (double x = 0.24; x < 0.49; x += 0.04) {
    EXPECT_FALSE(map.at(Layer::kGaussDiff, x, 0.0).has_value()) << x;
    EXPECT_EQ(*map.at(Layer::kEdgeMask, x, 0.0), 0.0) << x;
  }
  // The paper's normalised windows alone (the larger one averaging more of the lower slope)
  // read an edge there.
  params.edges_need_observed_window = false;
  const GridMap plain = build_map(seen, 0, 0, Vec3::Zero(), DilationShape{}, params);
  EXPECT_GT(*plain.at(Layer::kGaussDiff, 0.36, 0.0), params.mask_threshold_m);
  EXPECT_EQ(*plain.at(Layer::kEdgeMask, 0.36, 0.0), 1.0);
}

TEST(BuildMap, OriginOffsetMakesHeightsRelativeToThePulleyAxes) {
  // The robot's R origin 5 cm above its pulley axes: give the offset, flat ground reads 0.
  const auto flat = [](double, double) { return 0.0; };
  const core::Pose X_WR = core::make_pose(Vec3(0, 0, 0.132), 0, 0, 0);
  const GridMap map = build_map(test::height_field_cloud(flat, X_WR), 0, 0, Vec3(0, 0, -0.05),
                                DilationShape{}, GridMapParams{});
  EXPECT_NEAR(map.layer(Layer::kReference).abs().maxCoeff(), 0.0, 1e-9);
}

}  // namespace
}  // namespace crawlbench::perception

namespace crawlbench::perception {
namespace {

// MapBuilder does R → B, the crop and the voxel search in one pass, with the sums written
// out; the map must be the one the documented steps give, to the last bit: to_base_frame(),
// crop_radius(), dropping what the cylinders cannot reach, voxelize(), dilated_elevation().
TEST(MapBuilder, SameMapAsTheStepsOneByOne) {
  core::Rng rng(8);
  const GridMapParams params;
  MapBuilder builder(params);
  for (int trial = 0; trial < 12; ++trial) {
    const double step_x = rng.uniform(-0.4, 0.8), step_h = rng.uniform(-0.3, 0.3);
    const auto terrain = [&](double x, double y) {
      return (x >= step_x ? step_h : 0.0) + 0.05 * std::sin(7 * x) * std::cos(5 * y);
    };
    const core::Pose X_WR =
        core::make_pose(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.082), rng.uniform(-0.4, 0.4),
                        rng.uniform(-0.6, 0.6), rng.uniform(-3, 3));
    core::PointCloud cloud = test::height_field_cloud(terrain, X_WR, 1.4, rng.uniform(0.006, 0.03),
                                                      rng.uniform(0, 0.01));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    cloud.points_R.insert(cloud.points_R.end(),
                          {Vec3(nan, 0, 0), Vec3(0, nan, 0), Vec3(0.1, 0.1, nan),
                           Vec3(0.1, 0.1, 1e300), Vec3(1e300, 0, 0), Vec3(0, 0.3, -1e300)});
    const double roll = rng.uniform(-0.4, 0.4), pitch = rng.uniform(-0.6, 0.6);
    const Vec3 p_RO_R(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.1, 0.1));
    const DilationShape shape = trial % 3 == 2 ? DilationShape{0.05, 0.3} : DilationShape{};

    const GridMap built = builder.build(cloud, roll, pitch, p_RO_R, shape);

    GridMap stepwise(make_geometry(params));
    const GridGeometry& g = stepwise.geometry();
    std::vector<Vec3> points_B =
        crop_radius(to_base_frame(cloud.points_R, roll, pitch, p_RO_R), params.crop_radius_m);
    const double reach_x = ((g.size_x() - 1) / 2 + 0.5) * g.resolution() + shape.radius_m + 1e-9;
    const double reach_y =
        ((g.size_y() - 1) / 2 + 0.5) * g.resolution() + 0.5 * shape.width_m + 1e-9;
    std::erase_if(points_B, [&](const Vec3& p) {
      return std::abs(p.x()) > reach_x || std::abs(p.y()) > reach_y;
    });
    stepwise.layer(Layer::kElevation) =
        dilated_elevation(g, voxelize(points_B, params.voxel_size_m, params.crop_radius_m), shape);
    compute_reference_layers(stepwise, params);
    for (Layer layer : kAllLayers) {
      const LayerData& a = built.layer(layer);
      const LayerData& b = stepwise.layer(layer);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())), 0)
          << "trial " << trial << ", " << layer_name(layer);
    }
    EXPECT_GT(built.layer(Layer::kElevation).isFinite().count(), 100) << "trial " << trial;
  }
}

TEST(MapBuilder, ReusedBuffersGiveTheSameMapEveryTime) {
  const auto step = [](double x, double y) { return x >= 0.4 + 0.3 * y ? 0.25 : 0.0; };
  const core::Pose X_WR = core::make_pose(core::Vec3(0, 0, 0.082), 0.05, -0.1, 0.2);
  const core::PointCloud cloud = test::height_field_cloud(step, X_WR);
  const core::PointCloud flat = test::height_field_cloud([](double, double) { return 0.0; }, X_WR);
  MapBuilder builder{GridMapParams{}};
  const GridMap a = builder.build(cloud, 0.05, -0.1, core::Vec3::Zero(), DilationShape{});
  builder.build(flat, 0.05, -0.1, core::Vec3::Zero(), DilationShape{});
  const GridMap b = builder.build(cloud, 0.05, -0.1, core::Vec3::Zero(), DilationShape{});
  const GridMap c =
      build_map(cloud, 0.05, -0.1, core::Vec3::Zero(), DilationShape{}, GridMapParams{});
  for (Layer layer : kAllLayers) {
    // Bit-identical, NaN where NaN.
    EXPECT_TRUE(
        (a.layer(layer) == b.layer(layer) || (a.layer(layer).isNaN() && b.layer(layer).isNaN()))
            .all())
        << layer_name(layer);
    EXPECT_TRUE(
        (a.layer(layer) == c.layer(layer) || (a.layer(layer).isNaN() && c.layer(layer).isNaN()))
            .all())
        << layer_name(layer);
  }
}

}  // namespace
}  // namespace crawlbench::perception
