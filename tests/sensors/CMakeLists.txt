crawlbench_test(lidar_config_test SOURCES lidar_config_test.cpp DEPS crawlbench::sensors)
crawlbench_test(lidar_test SOURCES lidar_test.cpp DEPS crawlbench::sensors)
crawlbench_test(imu_test SOURCES imu_test.cpp DEPS crawlbench::sensors)
crawlbench_test(map_source_test SOURCES map_source_test.cpp DEPS crawlbench::sensors)
