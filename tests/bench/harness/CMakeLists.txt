if(TARGET crawlbench_harness_testing)
  crawlbench_benchmark(harness_scheduler_bench SOURCES scheduler_bench.cpp
                       DEPS crawlbench_harness_testing)
  add_dependencies(crawlbench_bench_all harness_scheduler_bench)
endif()
