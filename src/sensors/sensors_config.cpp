#include "sensors/sensors_config.hpp"

namespace crawlbench::sensors {

SensorsConfig read_sensors_config(const core::ConfigNode& node) {
  node.allow("kind");
  SensorsConfig c;
  const core::ConfigNode lidar = node.child("lidar");
  if (lidar.is_scalar()) {
    std::string preset;
    node.read_choice("lidar", preset, lidar_preset_names());
    if (!preset.empty() && preset != "custom") c.lidar = lidar_preset(preset);
    if (preset == "custom")
      node.error_at("lidar", "a custom LiDAR needs a block with channels_deg");
  } else if (lidar.exists()) {
    c.lidar = read_lidar_config(lidar);
  }
  const core::ConfigNode imu = node.child("imu");
  if (imu.exists()) c.imu = read_imu_config(imu);
  const core::ConfigNode map = node.child("map_source");
  if (map.is_scalar()) {
    std::string type;
    node.read_choice("map_source", type, map_source_names());
    for (size_t i = 0; i < map_source_names().size(); ++i) {
      if (map_source_names()[i] == type) c.map_source.type = static_cast<MapSourceType>(i);
    }
  } else if (map.exists()) {
    c.map_source = read_map_source_config(map);
  }
  return c;
}

}  // namespace crawlbench::sensors
