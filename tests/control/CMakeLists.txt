crawlbench_test(kanazawa_params_test SOURCES kanazawa_params_test.cpp DEPS crawlbench::control)
crawlbench_test(kanazawa_equations_test SOURCES kanazawa_equations_test.cpp DEPS crawlbench::control)
