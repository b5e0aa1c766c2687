crawlbench_library(robot
  SOURCES robot_config.cpp robot_loader.cpp tessellate.cpp
  DEPS crawlbench::core Eigen3::Eigen urdfdom::urdfdom_model assimp::assimp)
