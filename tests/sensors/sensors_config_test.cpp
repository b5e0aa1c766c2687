#include "sensors/sensors_config.hpp"

#include <gtest/gtest.h>

namespace crawlbench::sensors {
namespace {

SensorsConfig read(const std::string& yaml) {
  return core::read_config_string(yaml, "sensors.yaml", read_sensors_config);
}

TEST(SensorsConfig, Defaults) {
  const SensorsConfig c = read("kind: sensors\n");
  EXPECT_EQ(c.lidar.name, "os0-64");
  EXPECT_EQ(c.map_source.type, MapSourceType::kOracle);
  EXPECT_DOUBLE_EQ(c.imu.angle_noise_stddev_rad, 0.0);
}

TEST(SensorsConfig, ShortFormsAndBlocks) {
  SensorsConfig c = read("lidar: vlp16\nmap_source: lidar_accumulated\n");
  EXPECT_EQ(c.lidar.name, "vlp16");
  EXPECT_EQ(c.map_source.type, MapSourceType::kLidarAccumulated);
  c = read(R"(
lidar: {preset: os1-64, range_noise_stddev_m: 0.02}
imu: {angle_noise_stddev_deg: 0.2}
map_source: {type: lidar, }
)");
  EXPECT_EQ(c.lidar.name, "os1-64");
  EXPECT_DOUBLE_EQ(c.lidar.range_noise_stddev_m, 0.02);
  EXPECT_NEAR(c.imu.angle_noise_stddev_rad, core::kPi * 0.2 / 180.0, 1e-15);
  EXPECT_EQ(c.map_source.type, MapSourceType::kLidar);
}

TEST(SensorsConfig, RejectsUnknownNamesAndKeys) {
  EXPECT_THROW(read("lidar: vlp32\n"), core::ConfigError);
  EXPECT_THROW(read("map_source: oracel\n"), core::ConfigError);
  EXPECT_THROW(read("lidar: custom\n"), core::ConfigError);
  EXPECT_THROW(read("imu: {noise: 1}\n"), core::ConfigError);
  EXPECT_THROW(read("camera: {}\n"), core::ConfigError);
}

TEST(SensorsConfig, ShippedFileIsValid) {
  const SensorsConfig c = core::read_config_file(
      std::string(CRAWLBENCH_SOURCE_DIR) + "/configs/sensors/sensors_default.yaml",
      read_sensors_config);
  EXPECT_EQ(c.lidar.name, "os0-64");
}

}  // namespace
}  // namespace crawlbench::sensors
