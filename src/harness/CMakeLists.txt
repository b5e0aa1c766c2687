crawlbench_library(harness
  SOURCES aggregate.cpp catalog.cpp compute.cpp distributions.cpp gate.cpp history.cpp junit.cpp metrics.cpp
          inputs.cpp progress.cpp records.cpp run.cpp scheduler.cpp significance.cpp statistics.cpp
          suite.cpp trial.cpp
  DEPS crawlbench::core TBB::tbb nlohmann_json::nlohmann_json SQLite::SQLite3)

# The physics trial: where every layer meets. Separate from the harness mechanics so that
# those build and test without Bullet or Embree.
crawlbench_library(simulation_runner
  SOURCES simulation_runner.cpp map_dump.cpp
  DEPS crawlbench::harness crawlbench::sim crawlbench::sensors crawlbench::control
       crawlbench::terrain crawlbench::robot)
target_compile_definitions(crawlbench_simulation_runner PRIVATE
  CRAWLBENCH_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/crawlbench")

# `crawlbench run --mpi`: only when MPI was found (and CRAWLBENCH_WITH_MPI is ON).
if(MPI_CXX_FOUND)
  crawlbench_library(mpi
    SOURCES mpi_run.cpp
    DEPS crawlbench::harness MPI::MPI_CXX)
endif()
