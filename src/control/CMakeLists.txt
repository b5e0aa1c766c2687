crawlbench_library(control
  SOURCES kanazawa_params.cpp
  DEPS crawlbench::core crawlbench::perception)
