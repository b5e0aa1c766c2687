crawlbench_library(control
  SOURCES kanazawa_params.cpp controller.cpp kanazawa_equations.cpp kanazawa_controller.cpp
          baselines.cpp command_source.cpp controller_factory.cpp
  DEPS crawlbench::core crawlbench::perception)
