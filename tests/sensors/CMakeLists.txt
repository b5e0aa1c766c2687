crawlbench_test(lidar_config_test SOURCES lidar_config_test.cpp DEPS crawlbench::sensors)
crawlbench_test(lidar_test SOURCES lidar_test.cpp DEPS crawlbench::sensors)
