crawlbench_test(lidar_config_test SOURCES lidar_config_test.cpp DEPS crawlbench::sensors)
crawlbench_test(lidar_test SOURCES lidar_test.cpp DEPS crawlbench::sensors)
crawlbench_test(imu_test SOURCES imu_test.cpp DEPS crawlbench::sensors)
crawlbench_test(map_source_test SOURCES map_source_test.cpp DEPS crawlbench::sensors)
crawlbench_test(coverage_study SOURCES coverage_study.cpp DEPS crawlbench::sensors LABEL slow)
crawlbench_test(occlusion_test SOURCES occlusion_test.cpp DEPS crawlbench::sensors)
crawlbench_test(coverage_test SOURCES coverage_test.cpp DEPS crawlbench::sensors LABEL integration)
# Bullet only as the reference tracer of this test: the sensors library never links it.
crawlbench_test(bullet_comparison_test SOURCES bullet_comparison_test.cpp
                DEPS crawlbench::sensors crawlbench::bullet LABEL integration)
crawlbench_test(sensors_config_test SOURCES sensors_config_test.cpp DEPS crawlbench::sensors)
