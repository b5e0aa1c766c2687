#include "sensors/catalog.hpp"

namespace crawlbench::sensors {

core::Catalog catalog() {
  return {
      {"sensor", "vlp16", "LiDAR: Velodyne VLP-16, 16 channels over ±15°, 0.2° at 10 Hz"},
      {"sensor", "os0-64", "LiDAR (default): Ouster OS0-64, 64 channels over ±45°, 1024 × 10 Hz"},
      {"sensor", "os1-64", "LiDAR: Ouster OS1-64, 64 channels over ±22.5°, 1024 × 10 Hz"},
      {"sensor", "mid360", "LiDAR: Livox Mid-360-like non-repetitive, -7° to 52°, 200k pts/s"},
      {"sensor", "custom", "LiDAR: your own channel elevations, resolution and rate"},
      {"sensor", "imu", "IMU: roll, pitch and body rates with white noise and bias"},
      {"map source", "oracle", "exact terrain heights on a dense grid (the paper's assumption)"},
      {"map source", "lidar", "the latest LiDAR scan, with self-occlusion"},
      {"map source", "lidar_accumulated",
       "LiDAR scans of the last T s fused with odometry, optionally drifting"},
  };
}

}  // namespace crawlbench::sensors
