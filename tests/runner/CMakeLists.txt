# The paper's five experiments closed loop, oracle and lidar_accumulated: about 40 s of CPU.
crawlbench_test(paper_experiments_test LABEL integration
  SOURCES paper_experiments_test.cpp DEPS crawlbench::runner)

# run --dump-maps: a real trial's map and decisions at chosen times (about 4 s of CPU).
crawlbench_test(map_dump_test LABEL integration
  SOURCES map_dump_test.cpp DEPS crawlbench::runner nlohmann_json::nlohmann_json)
