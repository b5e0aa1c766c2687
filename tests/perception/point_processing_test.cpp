#include "perception/point_processing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>

#include "core/rng.hpp"
#include "perception/terrain_map.hpp"
#include "synthetic_terrain.hpp"

namespace crawlbench::perception {
namespace {

using core::Vec3;

TEST(ToBaseFrame, UndoesRollAndPitchAndShiftsTheOrigin) {
  // A point 1 m ahead of a robot pitched 30° nose down lies 0.5 m below its origin in B.
  const double pitch = core::deg_to_rad(30);
  const auto p = to_base_frame({Vec3(1, 0, 0)}, 0.0, pitch, Vec3::Zero());
  EXPECT_NEAR(p[0].x(), std::cos(pitch), 1e-12);
  EXPECT_NEAR(p[0].z(), -0.5, 1e-12);
  // Rolled 90° left side up: R's y axis points up in B.
  const auto q = to_base_frame({Vec3(0, 1, 0)}, core::deg_to_rad(90), 0.0, Vec3::Zero());
  EXPECT_NEAR(q[0].z(), 1.0, 1e-12);
  // The origin O of B sits at p_RO_R in R.
  const auto r = to_base_frame({Vec3(0, 0, 0)}, 0.0, 0.0, Vec3(0, 0, -0.05));
  EXPECT_NEAR(r[0].z(), 0.05, 1e-12);
}

TEST(CropRadius, KeepsThePlanarDiscAndDropsNonFinite) {
  const auto kept = crop_radius(
      {Vec3(0.6, 0.8, 5.0), Vec3(0.61, 0.8, 0.0), Vec3(NAN, 0, 0), Vec3(0, 0, -3)}, 1.0);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0], Vec3(0.6, 0.8, 5.0));
  EXPECT_EQ(kept[1], Vec3(0, 0, -3));
}

TEST(Voxelize, AveragesPointsSharingAVoxel) {
  const auto out = voxelize({Vec3(0.001, 0.002, 0.003), Vec3(0.003, 0.004, 0.005),
                             Vec3(0.5, 0.0, 0.0), Vec3(0.001, 0.0, 0.2)},
                            0.02, 1.0);
  ASSERT_EQ(out.size(), 3u);
  // Column (0, 0): z voxels 0 and 10, in z order; then column x = 25.
  EXPECT_NEAR((out[0] - Vec3(0.002, 0.003, 0.004)).norm(), 0.0, 1e-15);
  EXPECT_EQ(out[1], Vec3(0.001, 0.0, 0.2));
  EXPECT_EQ(out[2], Vec3(0.5, 0.0, 0.0));
}

TEST(Voxelize, ZeroSizeKeepsEveryPoint) {
  const std::vector<Vec3> in = {Vec3(0, 0, 0), Vec3(0, 0, 0)};
  EXPECT_EQ(voxelize(in, 0.0, 1.0).size(), 2u);
}

TEST(Voxelize, DropsPointsNoVoxelCanHold) {
  // Far, infinite and NaN coordinates are dropped before any integer cast (under UBSan a cast
  // of 1e30 to int is undefined behaviour, which the first version did).
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto out = voxelize({Vec3(1e30, 0, 0), Vec3(0, -1e30, 0), Vec3(0, 0, 1e30), Vec3(inf, 0, 0),
                             Vec3(0, nan, 0), Vec3(0, 0, -inf), Vec3(0.01, 0.01, 0.01)},
                            0.05, 1.0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].x(), 0.01, 1e-12);
}

// voxelize() against a map of voxels keyed by each coordinate's floor(c / voxel + 0.5), with
// the points of a voxel summed in input order: the same points to the last bit, in the same
// order (x, then y, then z). Coordinates on and next to voxel boundaries, where a product by
// 1/voxel would round differently from the quotient, are the ones that matter.
TEST(Voxelize, SameToTheLastBitAsAMapOfVoxels) {
  core::Rng rng(23);
  for (const double voxel : {0.02, 0.03, 0.1, 0.007}) {
    const double extent = 1.0;
    std::vector<Vec3> points;
    auto coordinate = [&]() {
      const double u = rng.uniform();
      const double k = std::round(rng.uniform(-extent / voxel, extent / voxel));
      if (u < 0.3) return (k + 0.5) * voxel;                       // on a boundary
      if (u < 0.5) return std::nextafter((k + 0.5) * voxel, 1.0);  // one ulp beside it
      if (u < 0.6) return std::nextafter((k - 0.5) * voxel, -1.0);
      return rng.uniform(-1.2 * extent, 1.2 * extent);  // some beyond the extent
    };
    for (int n = 0; n < 20000; ++n) {
      points.emplace_back(coordinate(), coordinate(), coordinate());
      if (n % 5 == 0) points.push_back(points.back() + Vec3(0, 0, 0.3 * voxel));
    }
    points.emplace_back(0.0, 0.0, std::numeric_limits<double>::quiet_NaN());
    points.emplace_back(0.0, 0.0, 1e300);
    std::map<std::tuple<double, double, double>, std::pair<Vec3, int>> voxels;
    const double half = std::ceil(extent / voxel);
    for (const Vec3& p : points) {
      const double ix = std::floor(p.x() / voxel + 0.5), iy = std::floor(p.y() / voxel + 0.5);
      const double iz = std::floor(p.z() / voxel + 0.5);
      if (std::abs(ix) > half || std::abs(iy) > half || !(std::abs(p.z() / voxel) < 1e15)) {
        continue;
      }
      auto& [sum, count] = voxels.try_emplace({ix, iy, iz}, Vec3::Zero(), 0).first->second;
      sum += p;
      ++count;
    }
    const std::vector<Vec3> out = voxelize(points, voxel, extent);
    ASSERT_EQ(out.size(), voxels.size()) << "voxel " << voxel;
    size_t k = 0;
    for (const auto& [key, voxel_sum] : voxels) {
      const Vec3 centroid = voxel_sum.first / static_cast<double>(voxel_sum.second);
      ASSERT_EQ(std::memcmp(out[k].data(), centroid.data(), sizeof(Vec3)), 0)
          << "voxel " << voxel << ", output " << k << ": " << out[k].transpose() << " against "
          << centroid.transpose();
      ++k;
    }
  }
}

// Eq. 1 on a single point, by hand. Point m = (0, 0, −r_p), r_p = 0.082, w_f = 0.091,
// α = 0.04. A cell is raised by r_p·sqrt(1 − (dx/r_p)²) where dx is the distance from m_x to
// the cell's footprint; it is reached when dx ≤ r_p and the footprint comes within w_f/2 in y.
TEST(DilatedElevation, SinglePointByHand) {
  const GridGeometry g(0.2, 0.2, 0.04);  // 11 x 11, centre (5, 5)
  const DilationShape shape{0.082, 0.091};
  const LayerData h = dilated_elevation(g, {Vec3(0, 0, -0.082)}, shape);
  const double at_002 = -0.082 + std::sqrt(0.082 * 0.082 - 0.02 * 0.02);  // −0.0024764
  const double at_006 = -0.082 + std::sqrt(0.082 * 0.082 - 0.06 * 0.06);  // −0.0261072
  EXPECT_NEAR(at_002, -0.0024764, 1e-7);
  EXPECT_NEAR(at_006, -0.0261072, 1e-7);
  for (int j = 4; j <= 6; ++j) {  // y = −0.04, 0, 0.04: footprint within 0.02 ≤ 0.0455
    EXPECT_NEAR(h(5, j), 0.0, 1e-15) << j;
    EXPECT_NEAR(h(4, j), at_002, 1e-12);
    EXPECT_NEAR(h(6, j), at_002, 1e-12);
    EXPECT_NEAR(h(3, j), at_006, 1e-12);
    EXPECT_NEAR(h(7, j), at_006, 1e-12);
    EXPECT_TRUE(std::isnan(h(2, j)));  // x = −0.12: footprint 0.10 > r_p away
    EXPECT_TRUE(std::isnan(h(8, j)));
  }
  for (int i = 0; i < 11; ++i) {  // y = ±0.08: footprint 0.06 > w_f/2 away
    EXPECT_TRUE(std::isnan(h(i, 3)));
    EXPECT_TRUE(std::isnan(h(i, 7)));
  }
}

TEST(DilatedElevation, OffCentrePointAndHighestWins) {
  const GridGeometry g(0.2, 0.2, 0.04);
  const DilationShape shape{0.082, 0.091};
  // m_x = 0.03 lies in the footprint [0.02, 0.06] of x = 0.04; x = 0 is 0.01 away.
  const LayerData h = dilated_elevation(g, {Vec3(0.03, 0, 0), Vec3(0.03, 0, -0.5)}, shape);
  EXPECT_NEAR(h(6, 5), 0.082, 1e-15);
  EXPECT_NEAR(h(5, 5), std::sqrt(0.082 * 0.082 - 0.01 * 0.01), 1e-12);
  // x = 0.12 (footprint from 0.10): 0.07 away.
  EXPECT_NEAR(h(8, 5), std::sqrt(0.082 * 0.082 - 0.07 * 0.07), 1e-12);
}

// The map as the first version computed it, writing every cell of every point's reach: the
// reference the run-length form must reproduce to the last bit.
LayerData dilated_elevation_cell_by_cell(const GridGeometry& g, const std::vector<Vec3>& points,
                                         const DilationShape& shape) {
  const double a = g.resolution(), half_cell = 0.5 * a, r = shape.radius_m;
  const double half_w = 0.5 * shape.width_m;
  LayerData h = LayerData::Constant(g.size_x(), g.size_y(), -INFINITY);
  const int c_x = (g.size_x() - 1) / 2, c_y = (g.size_y() - 1) / 2;
  for (const Vec3& m : points) {
    const int i_lo =
        std::max(0, static_cast<int>(std::ceil((m.x() - r - half_cell) / a - 1e-9)) + c_x);
    const int i_hi = std::min(
        g.size_x() - 1, static_cast<int>(std::floor((m.x() + r + half_cell) / a + 1e-9)) + c_x);
    const int j_lo =
        std::max(0, static_cast<int>(std::ceil((m.y() - half_w - half_cell) / a - 1e-9)) + c_y);
    const int j_hi =
        std::min(g.size_y() - 1,
                 static_cast<int>(std::floor((m.y() + half_w + half_cell) / a + 1e-9)) + c_y);
    for (int j = j_lo; j <= j_hi; ++j) {
      if (std::max(0.0, std::abs(g.cell_y(j) - m.y()) - half_cell) > half_w) continue;
      for (int i = i_lo; i <= i_hi; ++i) {
        const double dx = std::max(0.0, std::abs(g.cell_x(i) - m.x()) - half_cell);
        const double z = dx > r ? -INFINITY : m.z() + std::sqrt(r * r - dx * dx);
        if (z > h(i, j)) h(i, j) = z;
      }
    }
  }
  return (h == -INFINITY).select(kNoData, h);
}

TEST(DilatedElevation, SameToTheLastBitAsWritingEveryCell) {
  struct Case {
    GridGeometry geometry;
    DilationShape shape;
  };
  const std::vector<Case> cases = {
      {GridGeometry(1.0, 0.5, 0.05), DilationShape{0.082, 0.091}},  // the controller's map
      {GridGeometry(0.2, 0.2, 0.04), DilationShape{0.082, 0.091}},
      {GridGeometry(0.61, 0.37, 0.03), DilationShape{0.05, 0.3}},  // long runs in y
      {GridGeometry(0.5, 0.5, 0.1), DilationShape{0.2, 0.0}},      // a line in y
  };
  core::Rng rng(17);
  for (const Case& c : cases) {
    // Points over the map and beyond its edges (clipped reach), some on cell boundaries.
    std::vector<Vec3> points;
    const double half_x = 0.5 * c.geometry.size_x() * c.geometry.resolution() + 0.3;
    const double half_y = 0.5 * c.geometry.size_y() * c.geometry.resolution() + 0.3;
    for (int k = 0; k < 4000; ++k) {
      points.emplace_back(rng.uniform(-half_x, half_x), rng.uniform(-half_y, half_y),
                          rng.uniform(-0.3, 0.5));
    }
    for (int k = 0; k < 200; ++k) {
      const double a = c.geometry.resolution();
      points.emplace_back(a * (std::round(rng.uniform(-10, 10)) + 0.5),
                          a * (std::round(rng.uniform(-10, 10)) + 0.5), rng.uniform(-0.3, 0.5));
    }
    // Columns of points in ascending z, as voxelize() leaves a riser: the walk meets the top
    // one first and skips cells the lower ones cannot raise.
    for (int k = 0; k < 300; ++k) {
      const double x = rng.uniform(-half_x, half_x), y = rng.uniform(-half_y, half_y);
      for (int level = 0; level < 6; ++level) points.emplace_back(x, y, -0.3 + 0.02 * level);
    }
    const LayerData fast = dilated_elevation(c.geometry, points, c.shape);
    const LayerData reference = dilated_elevation_cell_by_cell(c.geometry, points, c.shape);
    ASSERT_EQ(fast.rows(), reference.rows());
    ASSERT_EQ(fast.cols(), reference.cols());
    EXPECT_EQ(std::memcmp(fast.data(), reference.data(), sizeof(double) * fast.size()), 0)
        << "resolution " << c.geometry.resolution();
    EXPECT_GT((fast == fast).count(), fast.size() / 2) << "most cells are reached";
  }
}

// The map of a tilted robot equals that of a level robot at the same place and heading,
// because the cloud is taken to B with the IMU's roll and pitch.
TEST(BuildMap, TiltedRobotSeesTheSameMapAsALevelOne) {
  const auto step = [](double x, double) { return x >= 0.35 ? 0.2 : 0.0; };
  const Vec3 position(0.0, 0.0, 0.082);
  const double yaw = 0.3;
  const double roll = core::deg_to_rad(-7), pitch = core::deg_to_rad(12);
  const core::Pose X_level = core::make_pose(position, 0, 0, yaw);
  const core::Pose X_tilted = core::make_pose(position, roll, pitch, yaw);
  const GridMapParams params;
  const DilationShape shape;
  const GridMap level =
      build_map(test::height_field_cloud(step, X_level), 0, 0, Vec3::Zero(), shape, params);
  const GridMap tilted =
      build_map(test::height_field_cloud(step, X_tilted), roll, pitch, Vec3::Zero(), shape, params);
  for (Layer layer : kAllLayers) {
    const LayerData& a = level.layer(layer);
    const LayerData& b = tilted.layer(layer);
    for (Eigen::Index k = 0; k < a.size(); ++k) {
      const double va = a.data()[k], vb = b.data()[k];
      if (std::isnan(va) || std::isnan(vb)) {
        EXPECT_EQ(std::isnan(va), std::isnan(vb)) << layer_name(layer) << " cell " << k;
      } else if (std::isinf(va) || std::isinf(vb)) {
        EXPECT_EQ(va, vb) << layer_name(layer) << " cell " << k;
      } else {
        EXPECT_NEAR(va, vb, 1e-9) << layer_name(layer) << " cell " << k;
      }
    }
  }
  // And the map is not trivially empty: flat ground reads 0 next to the robot.
  EXPECT_NEAR(*level.at(Layer::kElevation, 0.0, 0.0), 0.0, 1e-9);
}

}  // namespace
}  // namespace crawlbench::perception
