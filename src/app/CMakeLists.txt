crawlbench_library(app_commands
  SOURCES bench_command.cpp config_kinds.cpp frontier_command.cpp gate_command.cpp list_command.cpp
          merge_command.cpp
          registry.cpp replay_command.cpp report_command.cpp run_command.cpp terrain_command.cpp
          validate_command.cpp version_command.cpp
  DEPS crawlbench::core crawlbench::terrain crawlbench::robot crawlbench::sim
       crawlbench::sensors crawlbench::control crawlbench::hosting crawlbench::batch
       crawlbench::analysis crawlbench::study crawlbench::runner crawlbench::report CLI11::CLI11
       nlohmann_json::nlohmann_json)

target_compile_definitions(crawlbench_app_commands
  PRIVATE CRAWLBENCH_BENCHMARK_MANIFEST="${CRAWLBENCH_BENCHMARK_MANIFEST}")

add_executable(crawlbench main.cpp)
target_link_libraries(crawlbench PRIVATE crawlbench::app_commands crawlbench_options)

# `crawlbench run --mpi` exists when the MPI library was built (MPI found, CRAWLBENCH_WITH_MPI).
if(TARGET crawlbench_distributed)
  target_link_libraries(crawlbench_app_commands PUBLIC crawlbench::distributed)
  target_compile_definitions(crawlbench_app_commands PRIVATE CRAWLBENCH_HAVE_MPI=1)
endif()
