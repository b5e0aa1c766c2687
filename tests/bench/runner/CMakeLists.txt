# Whole closed-loop trials (the physics trial of src/runner) and the physics alone, as real-time
# factors per core.
crawlbench_benchmark(closed_loop_bench SOURCES closed_loop_bench.cpp
                     DEPS crawlbench::runner crawlbench::sim)
target_include_directories(closed_loop_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
add_dependencies(crawlbench_bench_all closed_loop_bench)
