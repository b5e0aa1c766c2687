crawlbench_test(robot_loader_test SOURCES robot_loader_test.cpp DEPS crawlbench::robot LABEL unit)
crawlbench_test(robot_config_test SOURCES robot_config_test.cpp DEPS crawlbench::robot LABEL unit)
