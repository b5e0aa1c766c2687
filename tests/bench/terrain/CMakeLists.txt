crawlbench_benchmark(terrain_bench SOURCES terrain_bench.cpp DEPS crawlbench::terrain PNG::PNG)
add_dependencies(crawlbench_bench_all terrain_bench)
