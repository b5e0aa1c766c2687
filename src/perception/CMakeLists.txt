crawlbench_library(perception
  SOURCES grid_map.cpp point_processing.cpp filters.cpp terrain_map.cpp layer_export.cpp
  DEPS crawlbench::core Eigen3::Eigen PNG::PNG)
