if(TARGET crawlbench_harness_testing)
  crawlbench_benchmark(harness_scheduler_bench SOURCES scheduler_bench.cpp
                       DEPS crawlbench_harness_testing)
  add_dependencies(crawlbench_bench_all harness_scheduler_bench)
endif()
# The calibration kernel that normalises tick times (src/harness/compute.hpp).
crawlbench_benchmark(harness_compute_bench SOURCES compute_bench.cpp DEPS crawlbench::harness)
add_dependencies(crawlbench_bench_all harness_compute_bench)
