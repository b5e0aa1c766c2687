# Every controller a trial can run, from its config: the built-ins behind the public API,
# plugins (dlopen) and external processes (posix_spawn, a socket, the JSON-lines protocol).
crawlbench_library(hosting
  SOURCES api_adapter.cpp child_process.cpp controller_factory.cpp external_controller.cpp
          external_protocol.cpp plugin_controller.cpp
  DEPS crawlbench::control crawlbench::controller_api crawlbench::core
       nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
