crawlbench_test(height_oracle_test SOURCES height_oracle_test.cpp DEPS crawlbench::terrain)
crawlbench_test(terrain_spec_test SOURCES terrain_spec_test.cpp DEPS crawlbench::terrain)
crawlbench_test(course_test SOURCES course_test.cpp DEPS crawlbench::terrain)
crawlbench_test(procedural_test SOURCES procedural_test.cpp DEPS crawlbench::terrain)
