crawlbench_library(terrain
  SOURCES course.cpp height_oracle.cpp mesh_builder.cpp mesh_file.cpp procedural.cpp rubble.cpp
          terrain_spec.cpp
  DEPS crawlbench::core Eigen3::Eigen assimp::assimp PNG::PNG)
