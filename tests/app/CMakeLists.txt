crawlbench_test(cli_test SOURCES cli_test.cpp LABEL integration DEPS crawlbench::core)
add_dependencies(cli_test crawlbench)
crawlbench_test(terrain_command_test SOURCES terrain_command_test.cpp DEPS crawlbench::app_commands)
crawlbench_test(run_determinism_test SOURCES run_determinism_test.cpp LABEL integration
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(run_determinism_test crawlbench)
if(CRAWLBENCH_BUILD_BENCHMARKS)
  crawlbench_test(bench_command_test SOURCES bench_command_test.cpp LABEL integration
    DEPS nlohmann_json::nlohmann_json)
  add_dependencies(bench_command_test crawlbench crawlbench_bench_all)
endif()
if(TARGET crawlbench_distributed)
  target_compile_definitions(run_determinism_test PRIVATE CRAWLBENCH_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
# The gate on real physics: the paper's and the fixed controller on the 0.40 m step, 8 seeded
# trials each (about 30 s of CPU, 15 s on two cores).
crawlbench_test(gate_command_test SOURCES gate_command_test.cpp LABEL integration)
add_dependencies(gate_command_test crawlbench)
