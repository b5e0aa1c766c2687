crawlbench_test(cli_test SOURCES cli_test.cpp LABEL integration DEPS crawlbench::core)
add_dependencies(cli_test crawlbench)
crawlbench_test(terrain_command_test SOURCES terrain_command_test.cpp DEPS crawlbench::app_commands)
crawlbench_test(run_determinism_test SOURCES run_determinism_test.cpp LABEL integration
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(run_determinism_test crawlbench)
