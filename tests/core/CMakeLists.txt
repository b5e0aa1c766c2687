crawlbench_test(config_reader_test SOURCES config_reader_test.cpp DEPS crawlbench::core)
crawlbench_test(rng_test SOURCES rng_test.cpp DEPS crawlbench::core)
crawlbench_test(text_test SOURCES text_test.cpp DEPS crawlbench::core)
crawlbench_test(frames_test SOURCES frames_test.cpp DEPS crawlbench::core)
