#pragma once
/// Everything a world's sensors are configured with, in one block (a suite's `sensors:` or a
/// `kind: sensors` file): the LiDAR, the IMU and the map source perception consumes.

#include "core/config_reader.hpp"
#include "sensors/imu.hpp"
#include "sensors/lidar_config.hpp"
#include "sensors/map_source.hpp"

namespace crawlbench::sensors {

struct SensorsConfig {
  LidarConfig lidar;           ///< default: the os0-64 preset
  ImuConfig imu;               ///< default: a perfect IMU
  MapSourceConfig map_source;  ///< default: oracle (the paper's assumption)
};

/// Reads `lidar:` (a preset name, e.g. `lidar: vlp16`, or a block as read_lidar_config
/// reads), `imu:` (read_imu_config) and `map_source:` (a type name, e.g.
/// `map_source: lidar_accumulated`, or a block as read_map_source_config reads). Each is
/// optional.
SensorsConfig read_sensors_config(const core::ConfigNode& node);

}  // namespace crawlbench::sensors
