crawlbench_library(sim SOURCES physics_config.cpp world.cpp DEPS
                       crawlbench::core crawlbench::robot crawlbench::bullet Eigen3::Eigen)
