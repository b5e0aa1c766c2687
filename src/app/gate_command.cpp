#include "app/gate_command.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "analysis/gate_run.hpp"
#include "analysis/history.hpp"
#include "analysis/junit.hpp"
#include "core/config_reader.hpp"
#include "core/error.hpp"
#include "core/files.hpp"

namespace crawlbench::app {

using analysis::baseline_json;
using analysis::evaluate_gate;
using analysis::gate_json;
using analysis::gate_markdown;
using analysis::gate_text;
using analysis::GateReport;
using analysis::GateRun;
using analysis::History;
using analysis::junit_xml;
using analysis::read_gate_run;
using batch::GateConfig;
using batch::read_gate_config;

namespace {

namespace fs = std::filesystem;

/// The `gate:` block of a results folder's suite.yaml. That file is the suite as run (each
/// scenario's trial document expanded), not a suite to read again: only its gate is read.
GateConfig read_results_gate(const fs::path& file) {
  auto document = core::ConfigDocument::load_file(file);
  if (!document->parsed()) document->finish();
  core::ConfigNode root = document->root();
  const GateConfig gate = read_gate_config(root.child("gate"));
  if (root.is_map()) {
    for (const auto& entry : root.yaml()) root.child(entry.first.Scalar()).accept_any();
  }
  document->finish();
  return gate;
}

}  // namespace

int run_gate(const GateInvocation& inv, std::ostream& out, std::ostream& err) {
  const fs::path& dir = inv.results;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw core::InputError("no results folder " + dir.string());
  if (!fs::exists(dir / "suite.yaml", ec)) {
    throw core::InputError(dir.string() + " has no suite.yaml (the suite as run, with its rules)");
  }
  if (!inv.baseline.empty() && inv.baseline_from_db) {
    throw core::InputError("give either --baseline or --baseline-from-db, not both");
  }
  if (inv.baseline_from_db && inv.db.empty()) {
    throw core::InputError("--baseline-from-db needs --db FILE");
  }
  const GateConfig gate = read_results_gate(dir / "suite.yaml");
  const GateRun candidate = read_gate_run(dir);
  if (gate.rules.empty() && inv.baseline.empty() && !inv.baseline_from_db) {
    throw core::InputError("nothing to check: the suite has no gate rules (gate.rules) and no " +
                           std::string("baseline was given"));
  }

  std::optional<History> history;
  int64_t run_id = 0;
  if (!inv.db.empty()) {
    history.emplace(inv.db);
    run_id = history->append_run(dir);
  }
  std::optional<GateRun> baseline;
  if (!inv.baseline.empty()) baseline = read_gate_run(inv.baseline);
  std::string missing_baseline_note;
  if (inv.baseline_from_db) {
    baseline = history->last_passing_run(candidate.context.value("suite", ""), run_id);
    if (!baseline) {
      missing_baseline_note = "no passing run of suite '" + candidate.context.value("suite", "") +
                              "' in " + inv.db.string() + ": no baseline comparison";
    }
  }

  GateReport report = evaluate_gate(gate, candidate, baseline ? &*baseline : nullptr, inv.options);
  if (!missing_baseline_note.empty())
    report.notes.insert(report.notes.begin(), missing_baseline_note);

  core::write_file_atomically(dir / "gate.json", gate_json(report).dump(2) + "\n");
  const std::string markdown = gate_markdown(report);
  core::write_file_atomically(dir / "gate.md", markdown);
  const fs::path junit = inv.junit.empty() ? dir / "junit.xml" : inv.junit;
  core::write_file_atomically(junit, junit_xml(report, candidate));
  if (!inv.markdown.empty()) {
    core::write_file_atomically(inv.markdown, markdown);
  } else if (!inv.github_step_summary.empty()) {
    std::ofstream summary(inv.github_step_summary, std::ios::app);
    summary << markdown << "\n";
    if (!summary) throw core::FileError("cannot append to " + inv.github_step_summary);
  }
  if (history) history->record_gate(run_id, report);

  out << gate_text(report);
  if (!inv.update_baseline.empty()) {
    if (report.passed) {
      core::write_file_atomically(inv.update_baseline, baseline_json(candidate).dump(1) + "\n");
      err << "gate: wrote baseline " << inv.update_baseline.string() << "\n";
    } else {
      err << "gate: baseline " << inv.update_baseline.string()
          << " not updated: the gate failed (run without --baseline to accept a change)\n";
    }
  }
  err << "gate: junit " << junit.string() << "\n";
  return report.passed ? 0 : 1;
}

void add_gate_command(CLI::App& app, CommandResult& result) {
  CLI::App* command = app.add_subcommand(
      "gate",
      "Check a run's results against its suite's gate rules and, with a baseline, test for "
      "significant regressions (McNemar on paired trials, else Fisher); write junit.xml and a "
      "markdown summary. Exit 0 pass, 1 fail, 2 bad input");
  auto inv = std::make_shared<GateInvocation>();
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
    GateInvocation i = *inv;
    i.results = *results;
    i.baseline = *baseline;
    i.db = *db;
    i.junit = *junit;
    i.markdown = *markdown;
    i.update_baseline = *update;
    if (*confidence >= 0) i.options.confidence = *confidence;
    if (const char* summary = std::getenv("GITHUB_STEP_SUMMARY")) i.github_step_summary = summary;
    const int code = run_gate(i, std::cout, std::cerr);
    result.exit_code = code == 0 ? core::ExitCode::kOk : core::ExitCode::kCriterionFailed;
  });
}

}  // namespace crawlbench::app
