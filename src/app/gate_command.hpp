#pragma once
/// `crawlbench gate RESULTS_DIR`: checks a run against its suite's gate rules and a baseline.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <ostream>
#include <string>

#include "analysis/gate.hpp"
#include "app/commands.hpp"

namespace crawlbench::app {

void add_gate_command(CLI::App& app, CommandResult& result);

/// `crawlbench gate` with its options parsed (the tests call it as the command does).
struct GateInvocation {
  std::filesystem::path results;   ///< RESULTS_DIR
  std::filesystem::path baseline;  ///< folder, summary.json or baseline file; empty = none
  std::filesystem::path db;        ///< SQLite history; empty = none
  bool baseline_from_db = false;   ///< baseline = the db's last passing run of the same suite
  analysis::GateOptions options;
  std::filesystem::path junit;            ///< empty = RESULTS_DIR/junit.xml
  std::filesystem::path markdown;         ///< empty = append to $GITHUB_STEP_SUMMARY if set
  std::filesystem::path update_baseline;  ///< write a baseline file here when the gate passes
  std::string github_step_summary;        ///< the value of $GITHUB_STEP_SUMMARY (or empty)
};

/// Runs the gate: reads, evaluates, writes RESULTS_DIR/gate.json, gate.md, junit.xml, the
/// markdown and the history, prints the report to `out`. Returns 0 pass, 1 fail; throws
/// core::InputError for bad input (exit 2).
int run_gate(const GateInvocation& invocation, std::ostream& out, std::ostream& err);

}  // namespace crawlbench::app
