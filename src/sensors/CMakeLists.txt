# Sensors: the Embree LiDAR, the IMU and the map sources perception consumes. No Bullet here.
crawlbench_library(sensors
  SOURCES embree_device.cpp ray_scene.cpp lidar_config.cpp lidar.cpp imu.cpp map_source.cpp
          catalog.cpp sensors_config.cpp
  DEPS crawlbench::core crawlbench::terrain embree)
