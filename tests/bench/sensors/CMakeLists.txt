# Sensor speed: the full LiDAR model against bare rtcIntersect1 and Bullet rayTest on the same
# scene and rays, and scans/s per preset. Bullet is linked here only as the reference.
crawlbench_benchmark(sensors_bench SOURCES sensors_bench.cpp
                     DEPS crawlbench::sensors crawlbench::bullet)
target_include_directories(sensors_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/sensors)
add_dependencies(crawlbench_bench_all sensors_bench)
