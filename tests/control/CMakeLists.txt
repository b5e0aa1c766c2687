crawlbench_test(kanazawa_params_test SOURCES kanazawa_params_test.cpp DEPS crawlbench::control)
crawlbench_test(kanazawa_equations_test SOURCES kanazawa_equations_test.cpp DEPS crawlbench::control)
crawlbench_test(kanazawa_controller_test SOURCES kanazawa_controller_test.cpp DEPS crawlbench::control)
crawlbench_test(baselines_test SOURCES baselines_test.cpp DEPS crawlbench::control)
crawlbench_test(command_source_test SOURCES command_source_test.cpp DEPS crawlbench::control)

