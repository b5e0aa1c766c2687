#pragma once
/// The gate (`crawlbench gate`): checks a run's results against the suite's `gate:` rules
/// and, given a baseline run, flags statistically significant regressions. Reference:
/// src/harness/README.md, "The gate".

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "harness/statistics.hpp"
#include "harness/suite.hpp"

namespace crawlbench::harness {

/// One trial as the gate pairs it: identity, seed, drawn parameters and whether it succeeded.
struct GateTrial {
  std::string trial_id;
  uint64_t seed = 0;
  nlohmann::json parameters = nlohmann::json::object();  ///< key path -> drawn value
  std::string outcome;  ///< success, tipped_over, ..., as in the record
  bool success = false;
  /// The trial's median tick CPU time on the reference machine (p50 x reference /
  /// calibration), µs; nullopt when no tick was timed.
  std::optional<double> tick_cpu_p50_norm_us;
};

/// One scenario of a run: the numbers the rules look at.
struct GateScenario {
  std::string name;
  size_t trials = 0;
  size_t successes = 0;
  size_t errors = 0;
  Interval success_interval;               ///< Wilson, at `interval_confidence`
  double interval_confidence = 0.95;       ///< the run's statistics.confidence
  std::optional<double> p95_max_tilt_rad;  ///< p95 over trials of each trial's max tilt
  std::optional<double> collision_rate;    ///< hull collisions per trial
  double wall_time_s = 0.0;                ///< sum over the scenario's trials
  double sim_time_s = 0.0;                 ///< sum over the scenario's trials
  /// Controller compute (summary.json's `compute`); nullopt when no trial timed a tick.
  std::optional<double> tick_cpu_p99_max_us;   ///< largest per-trial p99 of tick CPU time
  std::optional<double> tick_cpu_p50_norm_us;  ///< median over trials of the normalised p50
  /// Sim time / normalised CPU time over the timed trials, and their sim time.
  std::optional<double> real_time_factor_norm;
  double compute_sim_time_s = 0.0;
  std::vector<GateTrial> trial_list;  ///< empty when read from a summary.json
  double success_rate() const { return trials ? double(successes) / double(trials) : 0.0; }
};

/// A run (the candidate or the baseline) as the gate reads it.
struct GateRun {
  std::string source;  ///< where it was read: a folder, a file or "db:<file>#<run id>"
  nlohmann::json context = nlohmann::json::object();  ///< run.json
  std::vector<GateScenario> scenarios;                ///< in suite order
  bool has_trials = false;  ///< per-trial outcomes known (pairing possible)
  const GateScenario* find(const std::string& name) const;
};

/// From records (the lines of trials.jsonl) and run.json, summarised as `crawlbench run` does.
GateRun gate_run_from_records(const nlohmann::json& context,
                              const std::vector<nlohmann::json>& records);
/// Reads a results folder (run.json + trials.jsonl), a summary.json (no per-trial outcomes)
/// or a baseline file written by `--update-baseline`. Throws core::InputError.
GateRun read_gate_run(const std::filesystem::path& path);
/// The baseline file of `run` (see the README): context, per-scenario numbers, and each
/// trial's id, seed, parameters and outcome, so that a later gate can pair on it.
nlohmann::json baseline_json(const GateRun& run);

/// One check and its verdict.
struct GateCheck {
  std::string scenario;  ///< scenario name, or the rule's glob when it matched nothing
  std::string rule;      ///< min_success_rate, ..., regression.success, regression.p95_tilt, ...
  bool passed = true;
  std::string detail;  ///< the numbers and the comparison, one line
  nlohmann::json numbers = nlohmann::json::object();
};

struct GateOptions {
  std::optional<double> confidence;  ///< overrides gate.confidence, in (0, 1)
};

/// What the gate found.
struct GateReport {
  bool passed = true;
  std::string suite;
  std::string suite_hash;
  std::string results;   ///< the candidate's source
  std::string baseline;  ///< the baseline's source; empty = none
  double confidence = 0.95;
  double tilt_tolerance_deg = 2.0;
  double collision_tolerance = 0.05;
  std::vector<std::string> scenarios;  ///< the candidate's, in order, then missing ones
  std::vector<GateCheck> checks;
  std::vector<std::string> notes;  ///< e.g. why a comparison was unpaired
  size_t failed() const;
};

/// Evaluates the rules on `candidate`, and the regression tests against `baseline` if given.
/// A rule whose glob matches no scenario fails (a renamed scenario must not pass silently),
/// and so does a baseline scenario missing from the candidate.
GateReport evaluate_gate(const GateConfig& config, const GateRun& candidate,
                         const GateRun* baseline, const GateOptions& options = {});

/// The report as text lines (stdout): one line per check, then the verdict.
std::string gate_text(const GateReport& report);
/// The report as GitHub-flavoured markdown (fit for $GITHUB_STEP_SUMMARY).
std::string gate_markdown(const GateReport& report);
/// The report as JSON (gate.json).
nlohmann::json gate_json(const GateReport& report);

/// `crawlbench gate` as a library function.
struct GateInvocation {
  std::filesystem::path results;   ///< RESULTS_DIR
  std::filesystem::path baseline;  ///< folder, summary.json or baseline file; empty = none
  std::filesystem::path db;        ///< SQLite history; empty = none
  bool baseline_from_db = false;   ///< baseline = the db's last passing run of the same suite
  GateOptions options;
  std::filesystem::path junit;            ///< empty = RESULTS_DIR/junit.xml
  std::filesystem::path markdown;         ///< empty = append to $GITHUB_STEP_SUMMARY if set
  std::filesystem::path update_baseline;  ///< write a baseline file here when the gate passes
  std::string github_step_summary;        ///< the value of $GITHUB_STEP_SUMMARY (or empty)
};

/// Runs the gate: reads, evaluates, writes RESULTS_DIR/gate.json, gate.md, junit.xml, the
/// markdown and the history, prints the report to `out`. Returns 0 pass, 1 fail; throws
/// core::InputError for bad input (exit 2).
int run_gate(const GateInvocation& invocation, std::ostream& out, std::ostream& err);

}  // namespace crawlbench::harness
