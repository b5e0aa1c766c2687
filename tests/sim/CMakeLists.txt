crawlbench_test(world_test SOURCES world_test.cpp DEPS crawlbench::sim LABEL integration)
