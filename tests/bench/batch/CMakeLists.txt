if(TARGET crawlbench_batch_testing)
  crawlbench_benchmark(batch_scheduler_bench SOURCES scheduler_bench.cpp
                       DEPS crawlbench_batch_testing)
  add_dependencies(crawlbench_bench_all batch_scheduler_bench)
endif()
# The calibration kernel that normalises tick times (src/batch/compute.hpp).
crawlbench_benchmark(batch_compute_bench SOURCES compute_bench.cpp DEPS crawlbench::batch)
add_dependencies(crawlbench_bench_all batch_compute_bench)
