#include "robot/robot_config.hpp"

#include <gtest/gtest.h>

namespace crawlbench::robot {
namespace {

RobotConfig read(const std::string& text) {
  return core::read_config_string(text, "robot.yaml", read_robot_config);
}

TEST(RobotConfig, ReadsBelts) {
  RobotConfig c = read(R"(
kind: robot
belts:
  - {link: a, side: right, kind: flipper, axis: [0, -0.5, 0]}
tread_m: 0.5
flipper_limit_deg: 60
joint_pd: {rate_hz: 200, kp_Nm_per_rad: 100, kd_Nms_per_rad: 3}
)");
  ASSERT_EQ(c.belts.size(), 1u);
  EXPECT_EQ(c.belts[0].side, Side::kRight);
  EXPECT_EQ(c.belts[0].kind, BeltKind::kFlipper);
  EXPECT_NEAR(c.belts[0].axis_L.y(), -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.tread_m, 0.5);
  EXPECT_NEAR(c.flipper_limit_rad, 60 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(c.joint_pd.rate_hz, 200);
}

TEST(RobotConfig, RejectsBadValues) {
  EXPECT_THROW(read("kind: robot\nbelts: [{link: a, side: up, kind: main}]\n"), core::ConfigError);
  EXPECT_THROW(read("kind: robot\nbelts: [{link: a, side: left, kind: main}]\ntread_m: -1\n"),
               core::ConfigError);
  EXPECT_THROW(read("kind: terrain\nbelts: [{link: a, side: left, kind: main}]\n"),
               core::ConfigError);
  EXPECT_THROW(
      read("kind: robot\nbelts: [{link: a, side: left, kind: main}]\nflipper_joints: [a]\n"),
      core::ConfigError);
  EXPECT_THROW(read("kind: robot\nbelts: [{link: a, side: left, kind: main}]\ntypo_key: 1\n"),
               core::ConfigError);
}

}  // namespace
}  // namespace crawlbench::robot
