#pragma once
/// A run as the gate reads it: per scenario the numbers the rules look at, and per trial what
/// pairs it with a baseline. Read from a results folder, a summary.json or a baseline file
/// (`crawlbench gate --update-baseline`). Reference: src/analysis/README.md, "The gate".
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/statistics.hpp"

namespace crawlbench::analysis {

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
  core::Interval success_interval;         ///< Wilson, at `interval_confidence`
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
  /// Failed trials per failure mechanism (summary.json's failure_clusters; failures.hpp).
  std::map<std::string, size_t> failure_mechanisms;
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

}  // namespace crawlbench::analysis
