crawlbench_test(harness_statistics_test SOURCES statistics_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_distributions_test SOURCES distributions_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_suite_test SOURCES suite_test.cpp DEPS crawlbench::harness)
crawlbench_test(harness_metrics_test SOURCES metrics_test.cpp DEPS crawlbench::harness)
