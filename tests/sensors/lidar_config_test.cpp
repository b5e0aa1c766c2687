#include "sensors/lidar_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/frames.hpp"
#include "sensors/lidar.hpp"

namespace crawlbench::sensors {
namespace {

LidarConfig read(const std::string& yaml) {
  return core::read_config_string(yaml, "lidar.yaml", read_lidar_config);
}

TEST(LidarConfig, DefaultsAreTheOs064Preset) {
  const LidarConfig d;
  const LidarConfig os0 = lidar_preset("os0-64");
  EXPECT_EQ(d.channel_elevations_rad, os0.channel_elevations_rad);
  ASSERT_EQ(d.channel_elevations_rad.size(), 64u);
  EXPECT_NEAR(d.channel_elevations_rad.front(), core::deg_to_rad(-45.0), 1e-12);
  EXPECT_NEAR(d.channel_elevations_rad.back(), core::deg_to_rad(45.0), 1e-12);
  EXPECT_EQ(d.columns(), 1024);
  EXPECT_EQ(d.rays_per_scan(), 65536);
  EXPECT_DOUBLE_EQ(d.scan_period_s(), 0.1);
  EXPECT_DOUBLE_EQ(d.min_range_m, os0.min_range_m);
  EXPECT_DOUBLE_EQ(d.range_noise_stddev_m, os0.range_noise_stddev_m);
}

TEST(LidarConfig, Presets) {
  const LidarConfig vlp = lidar_preset("vlp16");
  EXPECT_EQ(vlp.channel_elevations_rad.size(), 16u);
  EXPECT_EQ(vlp.columns(), 1800);
  EXPECT_NEAR(vlp.channel_elevations_rad.front(), core::deg_to_rad(-15.0), 1e-12);
  const LidarConfig os1 = lidar_preset("os1-64");
  EXPECT_NEAR(os1.channel_elevations_rad.back() - os1.channel_elevations_rad.front(),
              core::deg_to_rad(45.0), 1e-12);
  const LidarConfig mid = lidar_preset("mid360");
  EXPECT_EQ(mid.pattern, ScanPattern::kNonRepetitive);
  EXPECT_EQ(mid.rays_per_scan(), 20000);
  EXPECT_THROW(lidar_preset("hdl64"), core::InputError);
}

TEST(LidarConfig, ReadsAPresetAndOverrides) {
  const LidarConfig c = read(R"(
kind: lidar
preset: vlp16
rotation_rate_hz: 20
range_noise_stddev_m: 0.03
angular_jitter_stddev_deg: 0.1
dropout_probability: 0.05
rolling_shutter: true
)");
  EXPECT_EQ(c.name, "vlp16");
  EXPECT_EQ(c.channel_elevations_rad.size(), 16u);
  EXPECT_DOUBLE_EQ(c.scan_period_s(), 0.05);
  EXPECT_DOUBLE_EQ(c.range_noise_stddev_m, 0.03);
  EXPECT_NEAR(c.angular_jitter_stddev_rad, core::deg_to_rad(0.1), 1e-15);
  EXPECT_TRUE(c.rolling_shutter);
}

TEST(LidarConfig, CustomChannels) {
  const LidarConfig c = read(R"(
preset: custom
channels_deg: [-30, -10, 0, 10]
horizontal_resolution_deg: 1.0
min_range_m: 0.2
max_range_m: 30
)");
  ASSERT_EQ(c.channel_elevations_rad.size(), 4u);
  EXPECT_NEAR(c.channel_elevations_rad[0], core::deg_to_rad(-30.0), 1e-12);
  EXPECT_EQ(c.columns(), 360);
}

TEST(LidarConfig, CustomWithoutChannelsIsAnError) {
  EXPECT_THROW(read("preset: custom\n"), core::ConfigError);
}

TEST(LidarConfig, RejectsBadValuesAndListsEveryProblem) {
  try {
    read(R"(
preset: os0_64
min_range_m: -1
dropout_probability: 1.5
channels_deg: [95]
unknown_key: 3
)");
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    const std::string text = e.diagnostics().format();
    EXPECT_GE(e.diagnostics().total(), 5u) << text;
    EXPECT_NE(text.find("os0-64"), std::string::npos) << text;  // did you mean
    EXPECT_NE(text.find("min_range_m"), std::string::npos) << text;
    EXPECT_NE(text.find("dropout_probability"), std::string::npos) << text;
    EXPECT_NE(text.find("unknown_key"), std::string::npos) << text;
  }
}

TEST(LidarConfig, MaxRangeMustExceedMinRange) {
  EXPECT_THROW(read("min_range_m: 5\nmax_range_m: 2\n"), core::ConfigError);
  LidarConfig c;
  c.max_range_m = 0.1;
  EXPECT_THROW(validate(c), core::InputError);
}

TEST(LidarConfig, ValidateReportsEveryProblem) {
  LidarConfig c;
  c.max_range_m = 0.1;         // below min_range_m
  c.range_median_columns = 4;  // even
  try {
    validate(c);
    ADD_FAILURE() << "an invalid LiDAR passed";
  } catch (const core::InputError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("2 problems"), std::string::npos) << text;
    EXPECT_NE(text.find("max_range_m"), std::string::npos) << text;
    EXPECT_NE(text.find("range_median_columns must be odd"), std::string::npos) << text;
  }
}

TEST(LidarConfig, MountOffsetIsReadAndShiftsTheSensor) {
  EXPECT_EQ(LidarConfig{}.mount_offset_m, (std::array<double, 3>{0.0, 0.0, 0.0}));
  const LidarConfig c = read("mount_offset_m: [0.01, -0.02, 0.19]\n");
  EXPECT_EQ(c.mount_offset_m, (std::array<double, 3>{0.01, -0.02, 0.19}));
  // The mast adds to the URDF's lidar_link pose along R's axes, whatever that pose's rotation.
  const core::Pose X_RL_urdf = core::make_pose(core::Vec3(0.1, 0.0, 0.15), 0.0, 0.3, 0.0);
  const Lidar lidar(c, X_RL_urdf);
  EXPECT_TRUE(lidar.X_RL().translation().isApprox(core::Vec3(0.11, -0.02, 0.34), 1e-12));
  EXPECT_TRUE(lidar.X_RL().linear().isApprox(X_RL_urdf.linear(), 1e-12));
}

TEST(LidarConfig, RangeMedianNeedsAnOddWindowAndASpinningPattern) {
  EXPECT_EQ(LidarConfig{}.range_median_columns, 1);  // off unless asked for
  const LidarConfig c = read("range_median_columns: 5\nrange_median_gate_m: 0.05\n");
  EXPECT_EQ(c.range_median_columns, 5);
  EXPECT_DOUBLE_EQ(c.range_median_gate_m, 0.05);
  EXPECT_THROW(read("range_median_columns: 4\n"), core::ConfigError);
  EXPECT_THROW(read("range_median_columns: 33\n"), core::ConfigError);
  EXPECT_THROW(read("range_median_gate_m: 0\n"), core::ConfigError);
  EXPECT_THROW(read("preset: mid360\nrange_median_columns: 3\n"), core::ConfigError);
}

TEST(LidarConfig, MountOffsetNeedsThreeComponentsWithinTwoMetres) {
  EXPECT_THROW(read("mount_offset_m: [0, 0.19]\n"), core::ConfigError);
  EXPECT_THROW(read("mount_offset_m: [0, 0, 2.5]\n"), core::ConfigError);
  LidarConfig c;
  c.mount_offset_m[2] = -3.0;
  EXPECT_THROW(validate(c), core::InputError);
}

TEST(LidarConfig, ShippedPresetFilesAreValid) {
  const std::filesystem::path dir =
      std::filesystem::path(CRAWLBENCH_SOURCE_DIR) / "configs/sensors";
  int count = 0;
  for (const std::string name : {"vlp16", "os0-64", "os1-64", "mid360"}) {
    const LidarConfig c = core::read_config_file(dir / (name + ".yaml"), read_lidar_config);
    EXPECT_EQ(c.name, name);
    EXPECT_GT(c.rays_per_scan(), 0);
    ++count;
  }
  EXPECT_EQ(count, 4);
}

}  // namespace
}  // namespace crawlbench::sensors
