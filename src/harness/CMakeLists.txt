crawlbench_library(harness
  SOURCES statistics.cpp distributions.cpp metrics.cpp trial.cpp suite.cpp
  DEPS crawlbench::core TBB::tbb nlohmann_json::nlohmann_json)
