# Suites into trials, trials onto threads, trials into records: no physics, no statistics
# beyond a trial's own metrics, so every batch mechanism builds and tests without Bullet.
crawlbench_library(batch
  SOURCES catalog.cpp compute.cpp distributions.cpp executor.cpp inputs.cpp metrics.cpp records.cpp
          run_context.cpp scheduler.cpp selection.cpp suite.cpp trial.cpp
  DEPS crawlbench::core Threads::Threads nlohmann_json::nlohmann_json)
