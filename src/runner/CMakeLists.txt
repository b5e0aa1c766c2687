# The physics trial: where terrain, robot, sim, sensors, perception, control and the
# controller hosts meet, behind batch::TrialRunner.
crawlbench_library(runner
  SOURCES simulation_runner.cpp map_dump.cpp robot_geometry.cpp
  DEPS crawlbench::batch crawlbench::sim crawlbench::sensors crawlbench::hosting
       crawlbench::control crawlbench::terrain crawlbench::robot)
