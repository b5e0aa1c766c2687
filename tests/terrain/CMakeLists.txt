crawlbench_test(height_oracle_test SOURCES height_oracle_test.cpp DEPS crawlbench::terrain)
crawlbench_test(terrain_spec_test SOURCES terrain_spec_test.cpp DEPS crawlbench::terrain)
crawlbench_test(course_test SOURCES course_test.cpp DEPS crawlbench::terrain)
crawlbench_test(procedural_test SOURCES procedural_test.cpp DEPS crawlbench::terrain)
crawlbench_test(rubble_test SOURCES rubble_test.cpp DEPS crawlbench::terrain)
crawlbench_test(mesh_file_test SOURCES mesh_file_test.cpp DEPS crawlbench::terrain PNG::PNG)
crawlbench_test(library_test SOURCES library_test.cpp DEPS crawlbench::terrain)
crawlbench_test(mesh_export_test SOURCES mesh_export_test.cpp DEPS crawlbench::terrain)
crawlbench_test(terrain_command_test
  SOURCES terrain_command_test.cpp ${PROJECT_SOURCE_DIR}/src/app/terrain_command.cpp
  DEPS crawlbench::terrain CLI11::CLI11)
