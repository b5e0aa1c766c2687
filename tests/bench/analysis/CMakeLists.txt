# The threshold search against a uniform grid on synthetic trials (issue 21: trials saved).
crawlbench_benchmark(analysis_threshold_bench SOURCES threshold_bench.cpp DEPS crawlbench::analysis)
target_include_directories(analysis_threshold_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(crawlbench_bench_all analysis_threshold_bench)
