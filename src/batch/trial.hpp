#pragma once
/// One trial of a suite and the interface that runs it.
///
/// Batch expands a suite into Trials (each a self-contained, distribution-free YAML
/// document plus its seed), hands each to a TrialRunner on a worker thread (or in a worker
/// process with --isolate) and records the TrialResult. The physics runner (sim + sensors +
/// control) implements TrialRunner; batch knows nothing of Bullet or Embree.

#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "batch/compute.hpp"
#include "batch/distributions.hpp"
#include "batch/metrics.hpp"

namespace crawlbench::batch {

struct SuiteSpec;
class WorkerResources;

/// Where each key of a scenario's trial document was written, by key path as the readers name
/// it ("terrain.height_m", "terrain.pieces[1]"): the suite, an include, a terrain file or the
/// scenario, the last writer winning as in the merge.
using KeyLocations = std::map<std::string, core::KeyOrigin>;

/// Where the robot starts, in W. z is optional: absent lets the runner place it on the terrain.
struct StartPose {
  double x_m = 0.0;           ///< any
  double y_m = 0.0;           ///< any
  std::optional<double> z_m;  ///< any; absent = dropped onto the terrain by the runner
  double yaw_rad = 0.0;       ///< yaw_deg in [-360, 360]
};
StartPose read_start_pose(const core::ConfigNode& node);

/// One trial: what to run and with which seed. Immutable once expanded.
struct Trial {
  std::string id;             ///< "<scenario>#<index>", unique within the suite
  std::string suite;          ///< suite name
  std::string scenario;       ///< scenario name
  size_t scenario_order = 0;  ///< position of the scenario in the suite (sort key)
  uint64_t index = 0;         ///< trial index within the scenario (0-based)
  size_t grid_point = 0;      ///< index % grid points: which point of the scenario's sweep
  uint64_t repetition = 0;    ///< index / grid points
  uint64_t seed = 0;          ///< core::trial_seed(suite seed, scenario, index)
  /// The resolved trial document as YAML text (no distributions left). Top-level keys:
  /// meta (suite, scenario, trial, seed, terrain_name), robot, controller, sensor, map_source,
  /// physics, success, metrics, terrain, start, command — each passed through from the
  /// suite (scenario values deep-merged over suite values) for the reader of its layer.
  std::string resolved_yaml;
  YAML::Node resolved;                     ///< the same document as a tree
  std::string scenario_hash;               ///< hex FNV-1a of resolved_yaml: identifies what was run
  std::vector<ParameterValue> parameters;  ///< every randomised or swept value, by key path
  /// What a search set over the scenario (TrialRef::overrides); the record's "search" object.
  std::vector<std::pair<std::string, double>> overrides;
  std::shared_ptr<const KeyLocations> key_locations;  ///< of its scenario; may be null
  // Batch-owned blocks, already read strictly from `resolved`:
  SuccessCriteria success;
  MetricsConfig metrics;
  StartPose start;
};

/// The trial's resolved document for a layer's reader: problems are reported at the user's
/// file and line (key_locations), naming the trial.
std::unique_ptr<core::ConfigDocument> load_trial_document(const Trial& trial);

/// Per-trial limits and signals handed to the runner. The runner must poll should_stop()
/// (cheap) at least once per control period and return promptly when it is true.
struct TrialContext {
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  double wall_time_limit_s = 0.0;             ///< 0 = none
  const std::atomic<bool>* cancel = nullptr;  ///< set on SIGINT: stop, the result is discarded
  bool record_trajectory = false;             ///< keep the 20 Hz trajectory in the result
  /// What the worker running this trial keeps between its trials (worker_resources.hpp);
  /// null when the trial runs outside a scheduler (then nothing outlives the trial).
  WorkerResources* worker = nullptr;

  bool out_of_wall_time() const { return std::chrono::steady_clock::now() > deadline; }
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  bool should_stop() const { return cancelled() || out_of_wall_time(); }
};

/// What a runner returns for one trial.
struct TrialResult {
  Outcome outcome = Outcome::kError;
  std::string message;             ///< why it ended (empty for a plain success)
  std::vector<std::string> flags;  ///< e.g. "started_in_goal"
  TrialMetrics metrics;
  std::vector<TrajectoryRow> trajectory;  ///< at metrics.record_rate_hz when recorded
  double wall_time_s = 0.0;               ///< set by the scheduler
  /// What the controller's ticks cost (nullopt when no tick ran); varies between runs.
  std::optional<ControllerCompute> compute;
};

/// The result of an observer, packaged (what a runner usually returns at the end).
TrialResult result_from_observer(const MetricsObserver& observer, bool record_trajectory);

/// Runs trials. One instance is shared by all worker threads: run() must be safe to call
/// concurrently (keep immutable, shared data such as the robot model as members, build the
/// per-trial world inside run()). Throwing from run() records the trial as error.
class TrialRunner {
 public:
  virtual ~TrialRunner() = default;
  virtual TrialResult run(const Trial& trial, const TrialContext& context) const = 0;
  /// The files run(trial) would read besides the suite itself (a robot and its meshes,
  /// terrain files, a plugin, an external program), for the run's input hashes (inputs.hpp).
  /// Throws what run() would for a file that cannot be found.
  virtual std::vector<std::filesystem::path> input_files(const Trial& trial) const { return {}; }
};

/// Builds the runner of a suite once per batch (loads the robot model etc.). May throw
/// core::InputError for a suite it cannot run.
using RunnerFactory = std::function<std::unique_ptr<TrialRunner>(const SuiteSpec&)>;

}  // namespace crawlbench::batch
