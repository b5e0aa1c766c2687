crawlbench_library(control
  SOURCES kanazawa_params.cpp controller.cpp kanazawa_equations.cpp kanazawa_controller.cpp
          baselines.cpp command_source.cpp
  DEPS crawlbench::core crawlbench::perception nlohmann_json::nlohmann_json)
