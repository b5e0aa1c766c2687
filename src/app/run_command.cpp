#include "app/run_command.hpp"

#include <csignal>
#include <iostream>
#include <memory>

#include "analysis/history.hpp"
#include "batch/selection.hpp"
#include "runner/map_dump.hpp"
#include "runner/simulation_runner.hpp"
#include "study/run.hpp"
#ifdef CRAWLBENCH_HAVE_MPI
#include "distributed/mpi_run.hpp"
#endif

namespace crawlbench::app {
namespace {

// SIGINT must reach the batch from a signal handler, which can only see process-wide state:
// this flag is the one place where that is unavoidable. Only `run` installs the handler.
std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) {
  g_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

// Under --mpi, SIGTERM is how mpirun ends the job when a rank dies (and srun at the time limit):
// the rank stops its trials, rank 0 says which were in flight (distributed/mpi_run.hpp).
std::atomic<int> g_terminated_by{0};

extern "C" void on_sigterm(int sig) { g_terminated_by.store(sig); }

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted.store(false);
  previous_ = std::signal(SIGINT, on_sigint);
}

InterruptScope::~InterruptScope() { std::signal(SIGINT, previous_); }

TerminationScope::TerminationScope() {
  g_terminated_by.store(0);
  previous_ = std::signal(SIGTERM, on_sigterm);
}

TerminationScope::~TerminationScope() { std::signal(SIGTERM, previous_); }

const std::atomic<int>* TerminationScope::signal() const { return &g_terminated_by; }

const std::atomic<bool>* InterruptScope::flag() const { return &g_interrupted; }

batch::RunnerFactory default_runner_factory() { return runner::simulation_runner_factory(); }

void RunFolderFlags::apply(study::RunOptions& options) const {
  options.output_dir = output;
  options.jobs = jobs;
  options.isolate = isolate;
  options.record = study::record_mode_from_string(record);
  options.resume = resume;
  if (wall_limit_s >= 0) options.wall_time_limit_s = wall_limit_s;
  for (const auto& d : terrain_dirs) options.terrain_dirs.emplace_back(d);
  if (quiet) options.progress = study::ProgressMode::kQuiet;
}

void add_run_folder_flags(CLI::App* command, RunFolderFlags& flags,
                          const std::string& default_output, const std::string& resume_help) {
  command->add_option("-o,--output", flags.output,
                      "Output folder (default " + default_output + ")");
  command->add_option("-j,--jobs", flags.jobs, "Parallel workers (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--isolate", flags.isolate,
                    "Run each trial in a worker process, so a crash is recorded, not fatal");
  command
      ->add_option("--record", flags.record,
                   "Save 20 Hz trajectories: all, failures or none (default none)")
      ->check(CLI::IsMember({"all", "failures", "none"}));
  command->add_flag("--resume", flags.resume, resume_help);
  command
      ->add_option("--wall-limit", flags.wall_limit_s,
                   "Wall-clock limit per trial in seconds (default: the suite's limits)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--terrain-dir", flags.terrain_dirs,
                      "Extra folder to look up 'terrain: NAME' in (repeatable)");
  command->add_flag("-q,--quiet", flags.quiet, "No progress output");
}

void add_run_command(CLI::App& app, CommandResult& result) {
  add_run_command(app, result, default_runner_factory());
}

void add_run_command(CLI::App& app, CommandResult& result, batch::RunnerFactory factory) {
  CLI::App* command = app.add_subcommand(
      "run",
      "Run a suite's trials in parallel and write trials.jsonl, trials.csv, summary.json, "
      "summary.md and the suite as run into the output folder; print the summary table");
  auto options = std::make_shared<study::RunOptions>();
  auto flags = std::make_shared<RunFolderFlags>();
  auto suite = std::make_shared<std::string>();
  auto shard = std::make_shared<std::string>();
  auto trials = std::make_shared<int64_t>(-1);
  auto mpi = std::make_shared<bool>(false);
  command->add_option("suite", *suite, "The suite file (kind: suite)")->required();
  add_run_folder_flags(command, *flags, "results/<suite>-<UTC timestamp>/",
                       "Continue a run in the output folder: skip the trials already recorded");
  command->add_flag("--list", options->list, "Print the expanded trials and run nothing");
  command->add_option(
      "--filter", options->selection.filter,
      "Run only the scenarios or trial ids matching these fnmatch globs (*, ?, [...]), "
      "comma-separated, e.g. 'step_*,stairs#[0-4]'; matching nothing is an error (exit 2)");
  command
      ->add_option("--trials", *trials,
                   "Repetitions per scenario (grid point), overriding the suite's")
      ->check(CLI::PositiveNumber);
  command->add_option("--trial", options->selection.trial_id,
                      "Run one trial by id (scenario#index), e.g. to re-run a failure");
  command->add_option("--shard", *shard,
                      "Run shard I of N (I/N, 0 <= I < N): every N-th trial from the I-th");
  command->add_flag("--mpi", *mpi,
                    "One run over the ranks of an MPI job (mpirun -np N crawlbench run ... --mpi): "
                    "rank 0 hands out trials and writes the outputs, every rank runs -j workers");
  auto dump_maps = std::make_shared<std::string>();
  command->add_option("--dump-maps", *dump_maps,
                      "At these simulated times (s, comma-separated, e.g. 6,9.5) write each "
                      "trial's controller map (every layer, CSV + PNG) and what it decided "
                      "(tick.json) into <output>/maps/<trial>/t<time>/; best with --trial");
  auto db = std::make_shared<std::string>();
  command->add_option("--db", *db,
                      "Append the finished run (metadata, per-scenario summary, trials) to "
                      "this SQLite history (created if needed)");
  command->callback([=, &result]() {
    study::RunOptions o = *options;
    o.suite_file = *suite;
    flags->apply(o);
    if (*trials > 0) o.selection.trials = static_cast<uint64_t>(*trials);
    if (!shard->empty()) {
      std::tie(o.selection.shard_index, o.selection.shard_count) = batch::parse_shard(*shard);
    }
    o.command_line = "crawlbench run " + *suite;
    batch::RunnerFactory run_factory = factory;
    std::shared_ptr<runner::MapDumper> dumper;
    if (!dump_maps->empty()) {
      if (*mpi) {
        throw core::InputError(
            "--dump-maps runs in one process, not under --mpi: re-run the trials of interest "
            "with --trial or --filter");
      }
      const std::vector<double> times = runner::parse_dump_times(*dump_maps);
      if (o.output_dir.empty() && !o.list) {
        batch::SuiteReadOptions read_options;
        read_options.terrain_dirs = o.terrain_dirs;
        o.output_dir =
            study::default_output_dir(batch::read_suite_file(o.suite_file, read_options).name);
      }
      dumper = std::make_shared<runner::MapDumper>(o.output_dir, times);
      // The dump needs the physics runner's ticks, whatever runner the command was given.
      run_factory = runner::simulation_runner_factory(runner::map_dump_observer(dumper));
    }
    const InterruptScope interrupt;
    study::RunReport report;
    {
      if (*mpi) {
#ifdef CRAWLBENCH_HAVE_MPI
        const TerminationScope termination;
        report = distributed::run_suite_mpi(o, run_factory, std::cout, std::cerr, &g_interrupted,
                                            termination.signal());
#else
        throw core::InputError(kBuiltWithoutMpi);
#endif
      } else {
        report = study::run_suite(o, run_factory, std::cout, std::cerr, &g_interrupted);
      }
    }
    if (dumper && !o.list) {
      std::cerr << "maps: " << dumper->written() << " dumps in " << dumper->directory().string()
                << "/\n";
    }
    // Under --mpi only rank 0 has an output folder: the other ranks' reports leave it empty.
    if (!db->empty() && !o.list && report.exit_code == 0 && !report.output_dir.empty()) {
      analysis::History history(*db);
      const int64_t run_id = history.append_run(report.output_dir);
      std::cerr << "history: run " << run_id << " in " << *db << "\n";
    }
    result.exit_code =
        report.exit_code == 0 ? core::ExitCode::kOk : static_cast<core::ExitCode>(report.exit_code);
  });
}

}  // namespace crawlbench::app
