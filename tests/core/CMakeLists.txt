crawlbench_test(config_reader_test SOURCES config_reader_test.cpp DEPS crawlbench::core)
crawlbench_test(rng_test SOURCES rng_test.cpp DEPS crawlbench::core)
crawlbench_test(text_test SOURCES text_test.cpp DEPS crawlbench::core)
crawlbench_test(frames_test SOURCES frames_test.cpp DEPS crawlbench::core)
crawlbench_test(tsan_test SOURCES tsan_test.cpp DEPS crawlbench::core TBB::tbb)
# Statistics on hand-computed and SciPy values (intervals, quantiles, percentiles, bins).
crawlbench_test(statistics_test SOURCES statistics_test.cpp DEPS crawlbench::core)
