#pragma once
/// The physics trial: terrain, Bullet world, sensors, map source, controller and command source
/// of one trial, stepped until its success criteria end it. This is the TrialRunner the
/// `crawlbench run` command uses; it is the only place where every layer meets.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "batch/trial.hpp"
#include "control/controller.hpp"
#include "core/frames.hpp"
#include "crawlbench/controller.hpp"
#include "robot/robot_config.hpp"
#include "robot/robot_model.hpp"
#include "sensors/embree_device.hpp"

namespace crawlbench::runner {

/// The `robot:` block of a trial: which robot.yaml, and per-trial changes to it.
struct RobotChoice {
  std::filesystem::path file = robot::kDefaultRobotFile;  ///< robot.yaml; data-path rules
  double mass_scale = 1.0;  ///< every link's mass and inertia times this, in [0.2, 5]
};

/// What the runner shows of one control tick to a TickObserver; valid during the call only.
struct TickView {
  const batch::Trial& trial;
  double time_s = 0.0;
  core::Pose X_WR;                ///< the simulation's true pose at the tick
  const api::TickInput& input;    ///< what the controller was given
  const api::TickOutput& output;  ///< what it answered
  /// A built-in controller's full output (map layers, flipper searches, pose target); null
  /// for plugins and external controllers, whose internals the runner cannot see.
  const control::ControlOutput* builtin = nullptr;
  /// The last physics step before the tick (contacts included); time 0 and no contacts at the
  /// first tick.
  const batch::StepSample& last_step;
};
/// Called after every control tick on the trial's worker thread, concurrently from several
/// workers (debugging: map dumps, diagnosis). Must be thread-safe.
using TickObserver = std::function<void(const TickView&)>;

class SimulationRunner final : public batch::TrialRunner {
 public:
  /// `suite_dir` resolves relative paths in the trials' blocks (robot files, meshes).
  explicit SimulationRunner(std::filesystem::path suite_dir, TickObserver on_tick = {});
  ~SimulationRunner() override;

  batch::TrialResult run(const batch::Trial& trial,
                         const batch::TrialContext& context) const override;
  /// robot.yaml, its URDF and the URDF's meshes; the terrain's mesh and heightmap files; a
  /// plugin library; an external controller's program and those arguments that name files.
  std::vector<std::filesystem::path> input_files(const batch::Trial& trial) const override;

 private:
  /// The robot model of a robot.yaml, loaded once and shared by every trial (thread-safe).
  std::shared_ptr<const robot::RobotModel> robot_model(const std::filesystem::path& file) const;

  std::filesystem::path suite_dir_;
  TickObserver on_tick_;
  std::shared_ptr<const sensors::EmbreeDevice> device_;  // one per process (DESIGN.md)
  mutable std::mutex mutex_;                             // guards models_
  mutable std::map<std::filesystem::path, std::shared_ptr<const robot::RobotModel>> models_;
};

/// Reads every block of a resolved trial as the runner would (terrain, robot choice, physics,
/// controller, command, map source, sensors) and reports problems to the trial document's
/// diagnostics; throws core::ConfigError listing all of them. `crawlbench validate` uses it
/// to check a suite's pass-through blocks before anything runs. A plugin controller is also
/// loaded and an external one started and greeted (hello, reset with the trial's params), so a
/// wrong path, API version, parameter or protocol is a core::InputError now, not an error in
/// every trial; `suite_dir` resolves their paths as the runner does.
void check_trial_setup(const batch::Trial& trial, const std::filesystem::path& suite_dir);

/// The factory `crawlbench run` hands the scheduler; `on_tick` goes to every runner it makes.
batch::RunnerFactory simulation_runner_factory(TickObserver on_tick = {});

}  // namespace crawlbench::runner
