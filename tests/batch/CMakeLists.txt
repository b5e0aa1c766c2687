crawlbench_test(distributions_test SOURCES distributions_test.cpp DEPS crawlbench::batch)
crawlbench_test(suite_test SOURCES suite_test.cpp DEPS crawlbench::batch)
crawlbench_test(metrics_test SOURCES metrics_test.cpp DEPS crawlbench::analysis)
# The controller compute block of a record: tick percentiles, calibration, clocks.
crawlbench_test(compute_test SOURCES compute_test.cpp DEPS crawlbench::batch)
# The run's input files and their hashes (loads the shipped robot through the physics trial's
# input list: under a second).
crawlbench_test(inputs_test SOURCES inputs_test.cpp DEPS crawlbench::runner)

# The synthetic runner is a test double (no physics) for the scheduler, run, gate and MPI
# tests of the layers above.
add_library(crawlbench_batch_testing STATIC synthetic_runner.cpp)
target_link_libraries(crawlbench_batch_testing PUBLIC crawlbench::batch
                      PRIVATE crawlbench_options)
target_include_directories(crawlbench_batch_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The executor's workers and their resources, on the synthetic runner.
crawlbench_test(executor_test SOURCES executor_test.cpp DEPS crawlbench_batch_testing)
