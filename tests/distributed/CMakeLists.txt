# Slurm job scripts (array of shards + dependent merge) against a local single-node Slurm.
crawlbench_test(slurm_scripts_test LABEL integration SOURCES slurm_scripts_test.cpp
  DEPS nlohmann_json::nlohmann_json crawlbench::batch)
target_compile_definitions(slurm_scripts_test PRIVATE
  SYNTHETIC_CRAWLBENCH="$<TARGET_FILE:synthetic_crawlbench>")
add_dependencies(slurm_scripts_test synthetic_crawlbench)
if(TARGET crawlbench_distributed)
  target_compile_definitions(slurm_scripts_test PRIVATE CRAWLBENCH_HAVE_MPI=1)
endif()

# The MPI work queue under mpirun: same records as a local run; a rank killed, then --resume.
if(TARGET crawlbench_distributed)
  crawlbench_test(mpi_run_test LABEL integration SOURCES mpi_run_test.cpp
    DEPS nlohmann_json::nlohmann_json crawlbench::distributed)
  target_compile_definitions(mpi_run_test PRIVATE
    SYNTHETIC_CRAWLBENCH="$<TARGET_FILE:synthetic_crawlbench>"
    CRAWLBENCH_MPIRUN="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_run_test synthetic_crawlbench)
endif()

# A finished trial's message between ranks, encoded and decoded without MPI running.
if(TARGET crawlbench_distributed)
  crawlbench_test(mpi_messages_test SOURCES mpi_messages_test.cpp DEPS crawlbench::distributed)
endif()
