#include "perception/grid_map.hpp"

#include <gtest/gtest.h>

namespace crawlbench::perception {
namespace {

TEST(GridGeometry, Table1MapHasOddCountsCentredOnTheRobot) {
  const GridGeometry g(0.8, 0.4, 0.04);
  EXPECT_EQ(g.size_x(), 41);
  EXPECT_EQ(g.size_y(), 21);
  EXPECT_DOUBLE_EQ(g.cell_x(20), 0.0);
  EXPECT_DOUBLE_EQ(g.cell_y(10), 0.0);
  EXPECT_NEAR(g.cell_x(40), 0.8, 1e-12);
  EXPECT_NEAR(g.cell_y(0), -0.4, 1e-12);
}

TEST(GridGeometry, IndexOfUsesCellFootprints) {
  const GridGeometry g(0.8, 0.4, 0.04);
  EXPECT_EQ((*g.index_of(0.0, 0.0))(0), 20);
  EXPECT_EQ((*g.index_of(0.019, 0.0))(0), 20);
  EXPECT_EQ((*g.index_of(0.021, 0.0))(0), 21);
  EXPECT_EQ((*g.index_of(0.0, -0.021))(1), 9);
  EXPECT_TRUE(g.index_of(0.819, 0.419).has_value());
  EXPECT_FALSE(g.index_of(0.821, 0.0).has_value());
  EXPECT_FALSE(g.index_of(0.0, -0.421).has_value());
}

TEST(GridMap, StartsWithoutDataAndLooksUpNearestCell) {
  GridMap map(GridGeometry(0.08, 0.08, 0.04));  // 5 x 5
  EXPECT_FALSE(map.at(Layer::kMedian, 0.0, 0.0).has_value());
  map.layer(Layer::kMedian)(3, 2) = 0.5;  // x = 0.04, y = 0
  EXPECT_EQ(map.at(Layer::kMedian, 0.05, 0.01), 0.5);
  EXPECT_FALSE(map.at(Layer::kMedian, 0.0, 0.0).has_value());
}

TEST(GridMap, InterpolatesBilinearlyOverCellsWithData) {
  GridMap map(GridGeometry(0.08, 0.08, 0.04));
  LayerData& h = map.layer(Layer::kReference);
  h.setZero();
  h(3, 2) = 0.4;  // x = 0.04
  // A quarter of the way from x = 0 to x = 0.04: 0.25 · 0.4.
  EXPECT_NEAR(*map.interpolate(Layer::kReference, 0.01, 0.0), 0.1, 1e-12);
  // A hole is skipped and the remaining weights renormalised: halfway between 0 and NaN -> 0.
  h(3, 2) = kNoData;
  EXPECT_NEAR(*map.interpolate(Layer::kReference, 0.02, 0.0), 0.0, 1e-12);
  EXPECT_FALSE(map.interpolate(Layer::kReference, 0.2, 0.0).has_value());
}

TEST(Layer, NamesRoundTrip) {
  for (Layer layer : kAllLayers) EXPECT_EQ(layer_from_name(layer_name(layer)), layer);
  EXPECT_EQ(layer_name(Layer::kMaskedDilation), "h_tilde");
  EXPECT_FALSE(layer_from_name("h_nope").has_value());
}

}  // namespace
}  // namespace crawlbench::perception
