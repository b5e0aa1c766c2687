crawlbench_test(progress_test SOURCES progress_test.cpp DEPS crawlbench::study)

# The run and merge commands as the binary has them, driven with the synthetic runner.
crawlbench_test(run_test LABEL integration
  SOURCES run_test.cpp
  DEPS crawlbench_batch_testing crawlbench::app_commands)

# run/merge with the synthetic runner as a program of its own, for tests that start processes
# (tests/distributed).
add_executable(synthetic_crawlbench synthetic_crawlbench.cpp)
target_link_libraries(synthetic_crawlbench PRIVATE crawlbench_batch_testing
                      crawlbench::app_commands crawlbench_options)

# `crawlbench frontier` with the synthetic runner: a known curve, -j, resume, refusals.
crawlbench_test(frontier_test LABEL integration
  SOURCES frontier_test.cpp
  DEPS crawlbench_batch_testing crawlbench::study crawlbench::app_commands)
