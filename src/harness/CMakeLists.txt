crawlbench_library(harness
  SOURCES aggregate.cpp catalog.cpp distributions.cpp metrics.cpp progress.cpp records.cpp run.cpp
          scheduler.cpp statistics.cpp suite.cpp trial.cpp
  DEPS crawlbench::core TBB::tbb nlohmann_json::nlohmann_json)
