crawlbench_benchmark(sim_bench SOURCES sim_bench.cpp DEPS crawlbench::sim)
target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
add_dependencies(crawlbench_bench_all sim_bench)
