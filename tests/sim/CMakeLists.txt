crawlbench_test(world_test SOURCES world_test.cpp DEPS crawlbench::sim LABEL integration)

crawlbench_test(climb_test SOURCES climb_test.cpp DEPS crawlbench::sim LABEL integration)
crawlbench_test(climb_explore SOURCES climb_explore.cpp DEPS crawlbench::sim LABEL slow)
