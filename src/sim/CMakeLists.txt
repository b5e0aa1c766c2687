crawlbench_library(sim
  SOURCES catalog.cpp physics_config.cpp world.cpp
  DEPS crawlbench::core crawlbench::robot crawlbench::bullet Eigen3::Eigen)
