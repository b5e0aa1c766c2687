// The bridge to the public API: the elevation grid given to controllers that ask for it, the
// output checks, and the built-in adapter.

#include "hosting/api_adapter.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/baselines.hpp"

namespace crawlbench::hosting {

using control::FixedController;
using control::FixedParams;
using control::Kinematics;
namespace {

/// Points of a 0.3 m step at x > 0.305 m (B; no point on a cell boundary), |y| <= 0.2 m, every 1
/// cm, expressed in R for a robot with the given roll and pitch and joint centre O (p_R = R_BR^T
/// p_B + O).
std::vector<double> step_cloud_R(double roll, double pitch, const core::Vec3& p_RO_R) {
  const core::Mat3 R_RB = (core::rot_y(pitch) * core::rot_x(roll)).transpose();
  std::vector<double> xyz;
  for (int ix = -79; ix <= 79; ++ix) {
    for (int iy = -20; iy <= 20; ++iy) {
      const double x = 0.01 * ix, y = 0.01 * iy;
      const core::Vec3 p_R = R_RB * core::Vec3(x, y, x > 0.305 ? 0.3 : 0.0) + p_RO_R;
      xyz.insert(xyz.end(), {p_R.x(), p_R.y(), p_R.z()});
    }
  }
  return xyz;
}

TEST(ElevationMapBuilder, GridInBTakesTheHighestPointPerCellAndUndoesTheTilt) {
  for (const double pitch_deg : {0.0, 10.0, -20.0}) {
    Kinematics k;
    k.joint_centre_R = core::Vec3(0.01, 0.0, 0.05);
    const api::Kinematics ka = to_api(k);
    const double roll = core::deg_to_rad(3.0), pitch = core::deg_to_rad(pitch_deg);
    const std::vector<double> xyz = step_cloud_R(roll, pitch, k.joint_centre_R);
    api::TickInput in{};
    in.roll_rad = roll;
    in.pitch_rad = pitch;
    in.kinematics = &ka;
    ElevationMapBuilder builder;
    EXPECT_EQ(builder.build(in), nullptr);  // no cloud, no map
    in.cloud_xyz_R = xyz.data();
    in.cloud_size = xyz.size() / 3;
    const api::ElevationMap* map = builder.build(in);
    ASSERT_NE(map, nullptr);
    EXPECT_EQ(map->cells_x, 41u);  // ±0.8 m at 0.04 m, centred
    EXPECT_EQ(map->cells_y, 21u);
    EXPECT_DOUBLE_EQ(map->x0_m, -0.8);
    EXPECT_DOUBLE_EQ(map->y0_m, -0.4);
    auto h = [&](double x, double y) {
      const long i = std::lround((x - map->x0_m) / map->resolution_m);
      const long j = std::lround((y - map->y0_m) / map->resolution_m);
      return map->heights_m[i * static_cast<long>(map->cells_y) + j];
    };
    EXPECT_NEAR(h(0.0, 0.0), 0.0, 1e-9) << pitch_deg;
    EXPECT_NEAR(h(0.6, 0.1), 0.3, 1e-9) << pitch_deg;
    // The cell at x = 0.28 spans [0.26, 0.30): all ground; the cell at 0.32 holds ground
    // (x = 0.30) and step (0.31-0.33) points: the highest wins.
    EXPECT_NEAR(h(0.28, 0.0), 0.0, 1e-9) << pitch_deg;
    EXPECT_NEAR(h(0.32, 0.0), 0.3, 1e-9) << pitch_deg;
    EXPECT_TRUE(std::isnan(h(0.0, 0.4))) << "no point at |y| > 0.2 m";
  }
}

TEST(CheckOutput, RefusesNonFiniteTargetsAndBadLabels) {
  api::TickOutput out{};
  EXPECT_NO_THROW(check_output(out, "c"));
  out.mode = "climbing";
  EXPECT_NO_THROW(check_output(out, "c"));
  out.mode = "";
  EXPECT_THROW(check_output(out, "c"), ControllerError);
  out.mode = "tab\there";
  EXPECT_THROW(check_output(out, "c"), ControllerError);
  const std::string long_label(64, 'x');
  out.mode = long_label.c_str();
  EXPECT_THROW(check_output(out, "c"), ControllerError);
  out.mode = nullptr;
  out.joint_targets_rad[2] = std::nan("");
  try {
    check_output(out, "plugin x");
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(), "plugin x returned a non-finite RF target");
  }
  out.joint_targets_rad[2] = 0;
  out.has_belt_speed = true;
  out.belt_speed_mps = INFINITY;
  EXPECT_THROW(check_output(out, "c"), ControllerError);
}

TEST(BuiltinController, PassesTheCloudAndReportsModesAndTargets) {
  FixedParams p;
  p.angles_rad = {0.1, -0.2, 0.3, -0.4};
  BuiltinController fixed(std::make_unique<FixedController>(p));
  EXPECT_STREQ(fixed.name(), "fixed");
  const api::Kinematics k = to_api(Kinematics{});
  api::TickInput in{};
  in.kinematics = &k;
  api::TickOutput out{};
  fixed.tick(in, out);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(out.joint_targets_rad[f], p.angles_rad[f]);
  EXPECT_EQ(out.mode, nullptr);  // Mode::kNone reads as "none"
  EXPECT_FALSE(out.has_belt_speed);
}

}  // namespace
}  // namespace crawlbench::hosting
