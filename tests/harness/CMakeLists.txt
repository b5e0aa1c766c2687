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

# Significance tests on hand-computed values; the gate, junit.xml (schema and a JUnit
# consumer: xmllint and python3-junitparser) and the SQLite history on synthetic runs.
crawlbench_test(harness_significance_test SOURCES significance_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_gate_test LABEL integration
  SOURCES gate_test.cpp DEPS crawlbench_harness_testing)
