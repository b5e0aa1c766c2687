crawlbench_test(cli_test SOURCES cli_test.cpp LABEL integration DEPS crawlbench::core)
add_dependencies(cli_test crawlbench)
