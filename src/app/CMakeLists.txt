crawlbench_library(app_commands
  SOURCES config_kinds.cpp list_command.cpp merge_command.cpp registry.cpp replay_command.cpp
          report_command.cpp run_command.cpp terrain_command.cpp validate_command.cpp
          version_command.cpp
  DEPS crawlbench::core crawlbench::terrain crawlbench::robot crawlbench::sim
       crawlbench::sensors crawlbench::control crawlbench::harness
       crawlbench::simulation_runner crawlbench::report CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(crawlbench main.cpp)
target_link_libraries(crawlbench PRIVATE crawlbench::app_commands crawlbench_options)
