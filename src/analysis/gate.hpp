#pragma once
/// The gate (`crawlbench gate`): checks a run's results against the suite's `gate:` rules
/// and, given a baseline run, flags statistically significant regressions. Reference:
/// src/analysis/README.md, "The gate".

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/gate_run.hpp"
#include "batch/suite.hpp"

namespace crawlbench::analysis {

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
GateReport evaluate_gate(const batch::GateConfig& config, const GateRun& candidate,
                         const GateRun* baseline, const GateOptions& options = {});

/// The report as text lines (stdout): one line per check, then the verdict.
std::string gate_text(const GateReport& report);
/// The report as GitHub-flavoured markdown (fit for $GITHUB_STEP_SUMMARY).
std::string gate_markdown(const GateReport& report);
/// The report as JSON (gate.json).
nlohmann::json gate_json(const GateReport& report);

}  // namespace crawlbench::analysis
