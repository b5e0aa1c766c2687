crawlbench_library(control
  SOURCES kanazawa_params.cpp controller.cpp kanazawa_equations.cpp kanazawa_controller.cpp
          baselines.cpp command_source.cpp api_adapter.cpp plugin_controller.cpp
          external_controller.cpp controller_factory.cpp
  DEPS crawlbench::core crawlbench::perception crawlbench::controller_api
       nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
