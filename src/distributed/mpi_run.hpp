#pragma once
/// `crawlbench run SUITE --mpi` (under mpirun or srun): one run spread over the ranks of an MPI
/// job, with the same output files as a local run.
///
/// Rank 0 owns the output folder: it runs run_suite() with a work queue as its executor, hands
/// trials out as slots free (a rank asks for as many trials as it has idle -j slots) and writes
/// every record. Every rank, rank 0 too, runs its own pool of -j trial threads. Ranks other
/// than 0 read the suite file themselves (it must be reachable on every node), check its hash
/// against rank 0's, and send each finished trial back as its trials.jsonl line. A rank's trials
/// run on batch::TrialExecutor, as a local run's do. MPI is called from the main thread of each
/// rank only (MPI_THREAD_FUNNELED); trial threads never call it.
/// Rank 0 appends every hand-out to `mpi_queue.log` in the output folder, so the trials in
/// flight when a rank dies are known (and printed on SIGTERM); `--resume` runs them again.

#include <atomic>
#include <filesystem>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "study/frontier.hpp"
#include "study/run.hpp"

namespace crawlbench::distributed {

/// Runs (or lists) a suite as one rank of an MPI job; initialises and finalises MPI if nobody
/// did. On rank 0 the report is run_suite's; on other ranks `trials_run` counts this rank's
/// trials. Throws core::InputError for bad input (on rank 0 after releasing the other ranks)
/// and for options the MPI mode does not support (--isolate).
///
/// `cancel` (SIGINT): no more trials are handed out, the trials in flight are cancelled and
/// come back, and the run ends as an interrupted local run does. `terminated_by` holds the
/// signal with which the launcher ends the job (SIGTERM: mpirun does so when a rank dies, srun
/// at the time limit), 0 until then: the rank stops its trials in flight, rank 0 prints them
/// and how to --resume, and the report's exit code is 128 + that signal, without waiting for
/// the other ranks or finalising MPI. The caller installs the handlers that set both.
study::RunReport run_suite_mpi(const study::RunOptions& options,
                               const batch::RunnerFactory& factory, std::ostream& out,
                               std::ostream& err, const std::atomic<bool>* cancel = nullptr,
                               const std::atomic<int>* terminated_by = nullptr);

/// `crawlbench frontier ... --mpi`: the same search as run_frontier, each round's trials spread
/// over the ranks as run_suite_mpi spreads a run's (rank 0 owns the folder and the search; a
/// rank asking for work between rounds waits for the next). Same options, signals and refusals
/// as run_suite_mpi; the records and the estimate are those of a local search.
study::FrontierReport run_frontier_mpi(const study::FrontierOptions& options,
                                       const batch::RunnerFactory& factory, std::ostream& out,
                                       std::ostream& err, const std::atomic<bool>* cancel = nullptr,
                                       const std::atomic<int>* terminated_by = nullptr);

/// One trial handed to a rank, as `mpi_queue.log` holds it.
struct QueueAssignment {
  int rank = 0;
  std::string trial_id;
};

/// The hand-outs in `mpi_queue.log` of the trials in `unrecorded` (the last one of each, in
/// order): given the trials trials.jsonl lacks, the trials that were in flight when the run
/// stopped. Empty when the file does not exist.
std::vector<QueueAssignment> handed_out(const std::filesystem::path& queue_log,
                                        const std::set<std::string>& unrecorded);

}  // namespace crawlbench::distributed
