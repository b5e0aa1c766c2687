crawlbench_library(sim
  SOURCES belt_contact.cpp catalog.cpp energy_audit.cpp joint_stop.cpp physics_config.cpp world.cpp
  DEPS crawlbench::core crawlbench::robot crawlbench::bullet Eigen3::Eigen)
