crawlbench_library(terrain
  SOURCES height_oracle.cpp mesh_builder.cpp
  DEPS crawlbench::core Eigen3::Eigen)
