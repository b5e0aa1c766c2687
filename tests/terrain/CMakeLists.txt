crawlbench_test(height_oracle_test SOURCES height_oracle_test.cpp DEPS crawlbench::terrain)
