#include "app/config_kinds.hpp"

#include "batch/selection.hpp"
#include "batch/suite.hpp"
#include "hosting/controller_factory.hpp"
#include "robot/robot_config.hpp"
#include "robot/robot_model.hpp"
#include "runner/simulation_runner.hpp"
#include "sensors/imu.hpp"
#include "sensors/lidar_config.hpp"
#include "sensors/map_source.hpp"
#include "sensors/sensors_config.hpp"
#include "sim/physics_config.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::app {
namespace {

template <typename Reader>
std::function<void(const core::ConfigNode&)> reading(Reader reader) {
  return [reader](const core::ConfigNode& root) {
    root.allow("kind");
    reader(root);
  };
}

// A suite: includes merged, terrains resolved, then the first trial of every grid point read
// as the physics runner would read it (its terrain and robot files loaded), so a bad value at
// any grid point, or a file that cannot be read, is found now. Every failing trial is reported.
void check_suite_file(const std::filesystem::path& file) {
  const batch::SuiteSpec suite = batch::read_suite_file(file);
  const std::filesystem::path suite_dir = std::filesystem::absolute(suite.file).parent_path();
  core::Diagnostics problems;
  const auto report = [&](const std::string& message) {
    core::Diagnostic d;
    d.where.file = suite.file.string();
    d.message = message;
    problems.add(d);
  };
  const uint64_t trials = batch::count_trials(suite, {});
  if (trials > batch::kMaxTrialsPerRun) {
    report("the suite holds " + std::to_string(trials) + " trials; one run holds at most " +
           std::to_string(batch::kMaxTrialsPerRun) +
           ", so `run` refuses it whole (run it with --trials N, --filter or --shard)");
  }
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const batch::ScenarioSpec& scenario = suite.scenarios[s];
    // A run refuses more trials than this, so a grid this large cannot be run whole either.
    if (scenario.grid_points > batch::kMaxTrialsPerRun) {
      report("scenario '" + scenario.name + "' has " + std::to_string(scenario.grid_points) +
             " grid points; one run holds at most " + std::to_string(batch::kMaxTrialsPerRun) +
             " trials, so use fewer grid values (its grid points were not checked)");
      continue;
    }
    for (uint64_t index = 0; index < scenario.grid_points; ++index) {
      try {
        runner::check_trial_setup(
            batch::make_trial(suite, {s, index, batch::trial_id(scenario.name, index)}), suite_dir);
      } catch (const core::ConfigError& e) {
        for (const core::Diagnostic& d : e.diagnostics().kept()) problems.add(d);
      } catch (const core::InputError& e) {
        report(e.what());  // names the trial
      }
    }
  }
  if (!problems.empty()) throw core::ConfigError(problems);
}

}  // namespace

const std::vector<ConfigKind>& config_kinds() {
  static const std::vector<ConfigKind> kinds = {
      {"suite", "scenarios, trials, randomised parameters, success criteria and gate rules",
       "configs/suites/default.yaml", [](const core::ConfigNode& root) { root.accept_any(); },
       check_suite_file},
      {"terrain", "one terrain spec (type: flat, step, stairs, rubble, ...)",
       "terrains/step_0.20.yaml", reading(terrain::read_terrain_spec), nullptr},
      {"robot", "robot.yaml: belts, flipper joints, sensor links, kinematics, joint PD",
       "assets/crawler/robot.yaml", reading(robot::read_robot_config),
       [](const std::filesystem::path& file) { robot::load_robot(file); }},
      {"controller", "a flipper controller and its parameters",
       "configs/controllers/kanazawa2025.yaml", reading(hosting::read_controller_config), nullptr},
      {"lidar", "a LiDAR: preset, channels, range, noise, dropout", "configs/sensors/os0-64.yaml",
       reading(sensors::read_lidar_config), nullptr},
      {"imu", "an IMU: noise and bias", "configs/sensors/imu.yaml",
       reading(sensors::read_imu_config), nullptr},
      {"sensors", "a world's sensors in one block: lidar, imu and map_source",
       "configs/sensors/sensors_default.yaml", reading(sensors::read_sensors_config), nullptr},
      {"map_source", "where the controller's map comes from: oracle, lidar, lidar_accumulated",
       "configs/sensors/map_lidar_accumulated.yaml", reading(sensors::read_map_source_config),
       nullptr},
      {"physics", "the Bullet world: time step, solver, friction, divergence limits",
       "(a suite's physics: block)", reading(sim::read_physics_config), nullptr},
  };
  return kinds;
}

}  // namespace crawlbench::app
