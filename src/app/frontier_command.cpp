#include "app/frontier_command.hpp"

#include <iostream>
#include <memory>

#include "app/run_command.hpp"
#include "core/error.hpp"
#include "study/frontier.hpp"
#ifdef CRAWLBENCH_HAVE_MPI
#include "distributed/mpi_run.hpp"
#endif

namespace crawlbench::app {

void add_frontier_command(CLI::App& app, CommandResult& result) {
  add_frontier_command(app, result, default_runner_factory());
}

void add_frontier_command(CLI::App& app, CommandResult& result, batch::RunnerFactory factory) {
  CLI::App* command = app.add_subcommand(
      "frontier",
      "Find where a scenario's success probability crosses a target as one parameter grows "
      "(e.g. the highest step climbed with 90 % reliability), with a credible interval: an "
      "adaptive, seeded search that places each batch of trials where it narrows the interval "
      "most. With a second --param, one search per slice of it traces the contour. Writes "
      "frontier.json and frontier.md beside the usual run outputs (trials.jsonl, summary, "
      "run.json); --resume continues an interrupted search");
  auto options = std::make_shared<study::FrontierOptions>();
  auto flags = std::make_shared<RunFolderFlags>();
  auto suite = std::make_shared<std::string>();
  auto params = std::make_shared<std::vector<std::string>>();
  auto trend = std::make_shared<std::string>("falling");
  auto confidence = std::make_shared<double>(-1.0);
  auto width = std::make_shared<double>(-1.0);
  auto band = std::make_shared<std::string>("simultaneous");
  auto mpi = std::make_shared<bool>(false);
  command->add_option("suite", *suite, "The suite file (kind: suite)")->required();
  command->add_option("--scenario", options->scenario, "The scenario to search in")->required();
  command
      ->add_option("--param", *params,
                   "KEY or KEY=LOWER:UPPER: a number of the scenario's trial document (e.g. "
                   "terrain.height_m=0.05:0.4); without a range, the bounds of the scenario's "
                   "uniform, int, grid or clip at KEY. The first is searched; a second one is "
                   "sliced (--slices values over its range, one search each)")
      ->required()
      ->expected(1, 2);
  command->add_option("--target", options->target,
                      "The success probability whose crossing is sought, in (0, 1) (default 0.9)");
  command->add_option("--confidence", *confidence,
                      "Two-sided level of the interval, in (0, 1) (default: the suite's "
                      "statistics.confidence, 0.95)");
  command
      ->add_option("--trend", *trend,
                   "falling: success becomes less likely as the parameter grows (a step "
                   "height; default); rising: more likely (friction)")
      ->check(CLI::IsMember({"falling", "rising"}));
  command
      ->add_option("--budget", options->budget,
                   "Trials per search, errors included (default 120; with a second --param, "
                   "per slice)")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--batch", options->batch,
                   "Trials placed at once and run in parallel (default 8). The result depends "
                   "on it, not on -j")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--width", *width,
                   "Stop a search early once its interval is at most this wide (the "
                   "parameter's unit)")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--slices", options->slices,
                   "Values of the second --param, evenly over its range (default 6)")
      ->check(CLI::Range(2, 1000));
  command
      ->add_option("--band", *band,
                   "With a second --param: simultaneous (default): the whole contour lies in "
                   "the band with the --confidence (each slice's interval at 1 - (1 - C)/M, "
                   "Bonferroni); pointwise: each slice's interval alone at C (narrower)")
      ->check(CLI::IsMember({"simultaneous", "pointwise"}));
  add_run_folder_flags(command, *flags, "results/<suite>-frontier-<UTC timestamp>/",
                       "Continue the search in the output folder: its recorded trials are "
                       "reused");
  command->add_flag("--mpi", *mpi,
                    "Over the ranks of an MPI job (mpirun -np N crawlbench frontier ... --mpi): "
                    "rank 0 runs the search and writes the outputs, every rank runs -j workers "
                    "of each round's trials; the same records and estimate as without");
  command->callback([=, &result]() {
    study::FrontierOptions o = *options;
    o.run.suite_file = *suite;
    flags->apply(o.run);
    o.run.command_line = "crawlbench frontier " + *suite;
    o.searched = study::parse_search_parameter(params->at(0));
    if (params->size() > 1) o.across = study::parse_search_parameter(params->at(1));
    o.trend = *trend == "rising" ? analysis::Trend::kRising : analysis::Trend::kFalling;
    if (*confidence >= 0) o.confidence = *confidence;
    if (*width > 0) o.width = *width;
    o.simultaneous_band = *band == "simultaneous";
    const InterruptScope interrupt;
    study::FrontierReport report;
    if (*mpi) {
#ifdef CRAWLBENCH_HAVE_MPI
      const TerminationScope termination;
      report = distributed::run_frontier_mpi(o, factory, std::cout, std::cerr, interrupt.flag(),
                                             termination.signal());
#else
      throw core::InputError(kBuiltWithoutMpi);
#endif
    } else {
      report = study::run_frontier(o, factory, std::cout, std::cerr, interrupt.flag());
    }
    result.exit_code =
        report.exit_code == 0 ? core::ExitCode::kOk : static_cast<core::ExitCode>(report.exit_code);
  });
}

}  // namespace crawlbench::app
