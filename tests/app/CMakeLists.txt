crawlbench_test(cli_test SOURCES cli_test.cpp LABEL integration DEPS crawlbench::core)
add_dependencies(cli_test crawlbench)
crawlbench_test(terrain_command_test SOURCES terrain_command_test.cpp DEPS crawlbench::app_commands)
