crawlbench_test(kanazawa_params_test SOURCES kanazawa_params_test.cpp DEPS crawlbench::control)
