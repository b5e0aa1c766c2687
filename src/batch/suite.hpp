#pragma once
/// Suites: the YAML description of a batch (kind: suite), read strictly, with includes, and
/// expanded deterministically into trials. See src/batch/README.md, "Suite files".

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "batch/distributions.hpp"
#include "batch/trial.hpp"
#include "core/config_reader.hpp"

namespace crawlbench::batch {

/// The `statistics:` block: how results are summarised.
struct StatisticsConfig {
  double confidence = 0.95;              ///< two-sided level of the Wilson interval, in (0, 1)
  double reliability_confidence = 0.90;  ///< one-sided level of demonstrated reliability, (0, 1)
  int bins = 5;                          ///< bins per continuous parameter, in [1, 100]
};

/// One rule of the `gate:` block (evaluated by `crawlbench gate`, issue 8). Absent = no check.
struct GateRule {
  std::string scenarios = "*";                    ///< glob over scenario names
  std::optional<double> min_success_rate;         ///< in [0, 1]
  std::optional<double> min_success_lower_bound;  ///< Wilson lower bound, in [0, 1]
  std::optional<double> max_p95_tilt_deg;         ///< in [0, 180]
  std::optional<double> max_collision_rate;       ///< hull collisions per trial, >= 0
  std::optional<int> max_errors;                  ///< >= 0
  /// Controller compute (src/batch/README.md, "Controller compute"):
  std::optional<double> max_tick_p99_ms;       ///< largest per-trial p99 of tick CPU time, ms, > 0
  std::optional<double> max_tick_slowdown;     ///< allowed factor over the baseline, >= 1
  std::optional<double> min_real_time_factor;  ///< normalised, over the matched scenarios, > 0
};

/// The `gate:` block, validated here and kept for the gate.
struct GateConfig {
  std::vector<GateRule> rules;
  double confidence = 0.95;           ///< of regression tests against a baseline, in (0, 1)
  double tilt_tolerance_deg = 2.0;    ///< allowed increase of p95 tilt, >= 0
  double collision_tolerance = 0.05;  ///< allowed increase of collision rate, >= 0
};

/// Reads a `gate:` block (absent: the defaults and no rules); problems are reported to the
/// node's document. read_suite_file uses it; `crawlbench gate` reads the suite as run with it.
GateConfig read_gate_config(const core::ConfigNode& node);

/// One scenario after includes and merging: the unresolved trial document.
struct ScenarioSpec {
  std::string name;
  uint64_t trials = 0;  ///< repetitions of every grid point, >= 1
  YAML::Node document;  ///< trial document with distributions still in it
  /// `document` as text: make_trial parses its own copy from it, because yaml-cpp does not
  /// promise that concurrent reads of one shared tree are safe.
  std::string document_yaml;
  std::vector<GridAxis> grid_axes;
  size_t grid_points = 1;      ///< product of the grid sizes
  std::string terrain_name;    ///< the terrains/ name, empty for an inline terrain
  core::SourceLocation where;  ///< where the scenario was written
  std::shared_ptr<const KeyLocations> key_locations;  ///< where its trial keys were written
  /// trials * grid_points, saturating at UINT64_MAX (a suite that large is refused by runs).
  uint64_t trial_count() const;
};

/// A suite: immutable once read, shared by every worker.
struct SuiteSpec {
  std::string name;
  uint64_t seed = 0;
  std::filesystem::path file;
  double wall_time_limit_s = 600.0;  ///< limits.wall_time_s >= 0 per trial, 0 = none
  StatisticsConfig statistics;
  GateConfig gate;
  std::vector<ScenarioSpec> scenarios;
  YAML::Node expanded;        ///< the suite as run: includes merged, terrains inlined
  std::string expanded_yaml;  ///< emitted `expanded`
  std::string hash;           ///< hex FNV-1a of expanded_yaml: identifies the suite
};

struct SuiteReadOptions {
  /// Folders searched for `terrain: NAME` (NAME.yaml), before the `terrains/` folders of the
  /// suite's directory and its ancestors.
  std::vector<std::filesystem::path> terrain_dirs;
};

/// Reads a suite file and everything it includes; throws core::ConfigError with every problem.
SuiteSpec read_suite_file(const std::filesystem::path& file, const SuiteReadOptions& options = {});
/// As read_suite_file for text; includes and terrain names resolve from `base_directory`.
SuiteSpec read_suite_string(const std::string& text, const std::string& name,
                            const std::filesystem::path& base_directory,
                            const SuiteReadOptions& options = {});

/// A value a search (`crawlbench frontier`) sets for one trial, over whatever the scenario
/// writes or draws at that key.
struct ParameterOverride {
  std::string key_path;  ///< a number of the trial document, e.g. "terrain.height_m"
  double value = 0.0;
};

/// A trial before resolution (cheap: the scheduler resolves it on the worker).
struct TrialRef {
  size_t scenario = 0;
  uint64_t index = 0;
  std::string id;
  /// Applied after the scenario's draws, in order; each is a parameter of the record (kind
  /// "search"). Empty for the trials of a suite.
  std::vector<ParameterOverride> overrides = {};
};

/// "scenario#index".
std::string trial_id(const std::string& scenario, uint64_t index);

/// Resolves one trial. Throws core::ConfigError when its drawn values break a rule of the
/// batch-owned blocks (success, metrics, start), core::InputError when an override names a key
/// the trial document has no number at.
Trial make_trial(const SuiteSpec& suite, const TrialRef& ref);

/// Hex of core::hash_string.
std::string hash_hex(const std::string& text);

}  // namespace crawlbench::batch
