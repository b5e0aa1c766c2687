# `crawlbench run --mpi`: only when MPI was found (and CRAWLBENCH_WITH_MPI is ON).
if(MPI_CXX_FOUND)
  crawlbench_library(distributed
    SOURCES mpi_messages.cpp mpi_run.cpp
    DEPS crawlbench::study crawlbench::batch MPI::MPI_CXX)
endif()
