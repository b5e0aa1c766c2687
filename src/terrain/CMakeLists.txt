crawlbench_library(terrain
  SOURCES course.cpp height_oracle.cpp library.cpp mesh_builder.cpp mesh_export.cpp mesh_file.cpp
          procedural.cpp
          resting.cpp rubble.cpp terrain_spec.cpp
  DEPS crawlbench::core Eigen3::Eigen assimp::assimp PNG::PNG)
# Where the library of named terrains lives in this source tree (the fallback of
# default_library_directory()).
set_property(SOURCE library.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             CRAWLBENCH_TERRAIN_LIBRARY="${PROJECT_SOURCE_DIR}/terrains")
