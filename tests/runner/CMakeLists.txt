# The paper's five experiments closed loop, oracle and lidar_accumulated: about 40 s of CPU.
crawlbench_test(paper_experiments_test LABEL integration
  SOURCES paper_experiments_test.cpp DEPS crawlbench::runner)

# run --dump-maps: a real trial's map and decisions at chosen times (about 4 s of CPU).
crawlbench_test(map_dump_test LABEL integration
  SOURCES map_dump_test.cpp DEPS crawlbench::runner nlohmann_json::nlohmann_json)

# The robot model's start height, ray meshes, map origin and centre of mass (hand-made ground).
crawlbench_test(robot_geometry_test SOURCES robot_geometry_test.cpp DEPS crawlbench::runner)
