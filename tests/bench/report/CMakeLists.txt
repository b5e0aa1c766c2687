crawlbench_benchmark(report_bench SOURCES report_bench.cpp DEPS crawlbench::report)
add_dependencies(crawlbench_bench_all report_bench)
