crawlbench_test(harness_statistics_test SOURCES statistics_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_distributions_test SOURCES distributions_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_suite_test SOURCES suite_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_metrics_test SOURCES metrics_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_progress_test SOURCES progress_test.cpp DEPS crawlbench::harness)

# The synthetic runner is a test double (no physics) for the scheduler and output tests.
add_library(crawlbench_harness_testing STATIC synthetic_runner.cpp)
target_link_libraries(crawlbench_harness_testing PUBLIC crawlbench::harness
                      PRIVATE crawlbench_options)
target_include_directories(crawlbench_harness_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The run and merge commands as the binary has them, driven with the synthetic runner.
crawlbench_test(harness_batch_test LABEL integration
  SOURCES batch_test.cpp
  DEPS crawlbench_harness_testing crawlbench::app_commands)

# The paper's five experiments closed loop, oracle and lidar_accumulated: about 40 s of CPU.
crawlbench_test(paper_experiments_test LABEL integration
  SOURCES paper_experiments_test.cpp DEPS crawlbench::simulation_runner)

# run --dump-maps: a real trial's map and decisions at chosen times (about 4 s of CPU).
crawlbench_test(map_dump_test LABEL integration
  SOURCES map_dump_test.cpp DEPS crawlbench::simulation_runner nlohmann_json::nlohmann_json)

# run/merge with the synthetic runner as a program of its own, for tests that start processes.
add_executable(synthetic_crawlbench synthetic_crawlbench.cpp)
target_link_libraries(synthetic_crawlbench PRIVATE crawlbench_harness_testing
                      crawlbench::app_commands crawlbench_options)

# Slurm job scripts (array of shards + dependent merge) against a local single-node Slurm.
crawlbench_test(slurm_scripts_test LABEL integration SOURCES slurm_scripts_test.cpp
  DEPS nlohmann_json::nlohmann_json crawlbench::harness)
target_compile_definitions(slurm_scripts_test PRIVATE
  SYNTHETIC_CRAWLBENCH="$<TARGET_FILE:synthetic_crawlbench>")
add_dependencies(slurm_scripts_test synthetic_crawlbench)
if(TARGET crawlbench_mpi)
  target_compile_definitions(slurm_scripts_test PRIVATE CRAWLBENCH_HAVE_MPI=1)
endif()

# The MPI work queue under mpirun: same records as a local run; a rank killed, then --resume.
if(TARGET crawlbench_mpi)
  crawlbench_test(mpi_run_test LABEL integration SOURCES mpi_run_test.cpp
    DEPS nlohmann_json::nlohmann_json crawlbench::mpi)
  target_compile_definitions(mpi_run_test PRIVATE
    SYNTHETIC_CRAWLBENCH="$<TARGET_FILE:synthetic_crawlbench>"
    CRAWLBENCH_MPIRUN="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_run_test synthetic_crawlbench)
endif()
# Significance tests on hand-computed values; the gate, junit.xml (schema and a JUnit
# consumer: xmllint and python3-junitparser) and the SQLite history on synthetic runs.
crawlbench_test(harness_significance_test SOURCES significance_test.cpp DEPS crawlbench::harness)
# The controller compute block of a record: tick percentiles, calibration, clocks.
crawlbench_test(harness_compute_test SOURCES compute_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_gate_test LABEL integration
  SOURCES gate_test.cpp DEPS crawlbench_harness_testing)

# The run's input files and their hashes (loads the shipped robot: under a second).
crawlbench_test(harness_inputs_test SOURCES inputs_test.cpp DEPS crawlbench::simulation_runner)
