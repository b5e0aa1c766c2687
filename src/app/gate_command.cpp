#include "app/gate_command.hpp"

#include <cstdlib>
#include <iostream>
#include <memory>

#include "harness/gate.hpp"

namespace crawlbench::app {

void add_gate_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "gate",
      "Check a run's results against its suite's gate rules and, with a baseline, test for "
      "significant regressions (McNemar on paired trials, else Fisher); write junit.xml and a "
      "markdown summary. Exit 0 pass, 1 fail, 2 bad input");
  auto inv = std::make_shared<harness::GateInvocation>();
  auto results = std::make_shared<std::string>();
  auto baseline = std::make_shared<std::string>();
  auto db = std::make_shared<std::string>();
  auto junit = std::make_shared<std::string>();
  auto markdown = std::make_shared<std::string>();
  auto update = std::make_shared<std::string>();
  auto confidence = std::make_shared<double>(-1.0);
  command->add_option("results", *results, "The results folder of a run (crawlbench run -o)")
      ->required();
  command->add_option("--baseline", *baseline,
                      "Baseline: a results folder, its summary.json (unpaired tests only) or "
                      "a baseline file written by --update-baseline");
  command->add_option("--db", *db, "SQLite history: append this run and the gate's verdict to it");
  command->add_flag("--baseline-from-db", inv->baseline_from_db,
                    "Baseline: the last passing run of the same suite in --db");
  command
      ->add_option("--confidence", *confidence,
                   "One-sided confidence of the regression tests (default: the suite's "
                   "gate.confidence, else 0.95)")
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--junit", *junit, "Where to write junit.xml (default RESULTS/junit.xml)");
  command->add_option("--markdown", *markdown,
                      "Write the markdown summary here (default: append it to the file "
                      "$GITHUB_STEP_SUMMARY names, if set); always also RESULTS/gate.md");
  command->add_option("--update-baseline", *update,
                      "When the gate passes, write this run as a baseline file here");
  command->callback([=, &result]() {
    harness::GateInvocation i = *inv;
    i.results = *results;
    i.baseline = *baseline;
    i.db = *db;
    i.junit = *junit;
    i.markdown = *markdown;
    i.update_baseline = *update;
    if (*confidence >= 0) i.options.confidence = *confidence;
    if (const char* summary = std::getenv("GITHUB_STEP_SUMMARY")) i.github_step_summary = summary;
    const int code = harness::run_gate(i, std::cout, std::cerr);
    result.exit_code = code == 0 ? core::ExitCode::kOk : core::ExitCode::kCriterionFailed;
  });
}

}  // namespace crawlbench::app
