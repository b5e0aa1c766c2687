# What a run's records say: summaries, significance tests, the gate's rules, JUnit and the
# SQLite history (the only layer that links SQLite).
crawlbench_library(analysis
  SOURCES aggregate.cpp gate.cpp gate_run.cpp history.cpp junit.cpp significance.cpp
          failures.cpp success_curve.cpp
  DEPS crawlbench::batch nlohmann_json::nlohmann_json SQLite::SQLite3)
