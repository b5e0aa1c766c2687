#include "runner/simulation_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <type_traits>
#include <variant>

#include "batch/compute.hpp"
#include "batch/suite.hpp"
#include "batch/worker_resources.hpp"
#include "control/command_source.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "hosting/api_adapter.hpp"
#include "hosting/controller_factory.hpp"
#include "hosting/external_controller.hpp"
#include "runner/robot_geometry.hpp"
#include "sensors/imu.hpp"
#include "sensors/lidar.hpp"
#include "sensors/lidar_config.hpp"
#include "sensors/map_source.hpp"
#include "sensors/ray_scene.hpp"
#include "sensors/sensors_config.hpp"
#include "sim/physics_config.hpp"
#include "sim/world.hpp"
#include "terrain/height_oracle.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::runner {

using batch::CalibrationSampler;
using batch::load_trial_document;
using batch::MetricsConfig;
using batch::MetricsObserver;
using batch::process_cpu_s;
using batch::result_from_observer;
using batch::RunnerFactory;
using batch::StartPose;
using batch::StepSample;
using batch::SuiteSpec;
using batch::thread_cpu_s;
using batch::TickTimer;
using batch::to_string;
using batch::Trial;
using batch::TrialContext;
using batch::TrialResult;
using batch::TrialRunner;
using hosting::BuiltinController;
using hosting::ControllerError;
using hosting::ExternalController;
using hosting::ExternalSpec;
using hosting::PluginSpec;
namespace {

namespace fs = std::filesystem;

/// Everything a trial is built from, read strictly from its resolved document.
struct TrialSetup {
  RobotChoice robot;
  terrain::TerrainSpec terrain;
  sim::PhysicsConfig physics;
  std::string controller_type = "kanazawa2025";         ///< `controller: NAME`: defaults
  std::optional<hosting::ControllerConfig> controller;  ///< `controller: {type: ..., ...}`
  control::CommandParams command = control::ConstantCommandParams{};
  sensors::MapSourceConfig map_source;
  sensors::LidarConfig lidar = sensors::lidar_preset("os0-64");
  sensors::ImuConfig imu;
  double control_rate_hz = 20.0;
};

RobotChoice read_robot_choice(const core::ConfigNode& node) {
  RobotChoice choice;
  if (!node.exists()) return choice;
  if (node.is_scalar()) {
    choice.file = node.as_string().value_or(choice.file.string());
    return choice;
  }
  std::string file = choice.file.string();
  node.read("file", file);
  choice.file = file;
  node.read("mass_scale", choice.mass_scale, core::Range::closed(0.2, 5.0));
  return choice;
}

TrialSetup read_setup(const core::ConfigNode& root) {
  TrialSetup setup;
  // Blocks batch has read already (make_trial).
  for (const char* key : {"meta", "success", "metrics", "start"}) root.allow(key);
  setup.robot = read_robot_choice(root.child("robot"));
  if (root.require("terrain")) setup.terrain = terrain::read_terrain_spec(root.child("terrain"));
  setup.physics = sim::read_physics_config(root.child("physics"));
  const core::ConfigNode controller = root.child("controller");
  if (controller.is_scalar()) {
    setup.controller_type = controller.as_string().value_or(setup.controller_type);
  } else if (controller.exists()) {
    setup.controller = hosting::read_controller_config(controller);
    if (const auto* k = std::get_if<control::KanazawaParams>(&setup.controller->params)) {
      setup.control_rate_hz = k->pose_control.control_rate_hz;
    } else if (setup.controller->type == "plugin" || setup.controller->type == "external") {
      setup.control_rate_hz = setup.controller->control_rate_hz;
    }
  }
  if (root.has("command")) setup.command = control::read_command_params(root.child("command"));
  // `sensor:` holds the LiDAR, the IMU and optionally the map source; a top-level
  // `map_source:` (a name or a block) overrides the latter, so suites can sweep it alone.
  const sensors::SensorsConfig sensors_config = sensors::read_sensors_config(root.child("sensor"));
  setup.lidar = sensors_config.lidar;
  setup.imu = sensors_config.imu;
  setup.map_source = sensors_config.map_source;
  const core::ConfigNode map_source = root.child("map_source");
  if (map_source.is_scalar()) {
    std::string name;
    root.read_choice("map_source", name, sensors::map_source_names());
    for (auto type : {sensors::MapSourceType::kOracle, sensors::MapSourceType::kLidar,
                      sensors::MapSourceType::kLidarAccumulated}) {
      if (sensors::map_source_name(type) == name) setup.map_source.type = type;
    }
  } else if (map_source.exists()) {
    setup.map_source = sensors::read_map_source_config(map_source);
  }
  return setup;
}

/// The trial's controller behind the public API. A plugin's path is resolved like the suite's
/// data paths; an external controller runs in the suite's folder.
std::unique_ptr<api::Controller> make_trial_controller(const TrialSetup& setup,
                                                       const fs::path& suite_dir,
                                                       hosting::ExternalChildPool& children) {
  if (!setup.controller) {
    return std::make_unique<hosting::BuiltinController>(
        hosting::make_controller(setup.controller_type));
  }
  hosting::ControllerConfig config = *setup.controller;
  if (auto* plugin = std::get_if<hosting::PluginSpec>(&config.params)) {
    plugin->path = core::resolve_data_path(plugin->path, suite_dir);
  } else if (auto* external = std::get_if<hosting::ExternalSpec>(&config.params)) {
    external->working_directory = fs::absolute(suite_dir);
  }
  return hosting::instantiate_controller(config, children);
}

}  // namespace

SimulationRunner::SimulationRunner(fs::path suite_dir, TickObserver on_tick)
    : suite_dir_(std::move(suite_dir)),
      on_tick_(std::move(on_tick)),
      device_(sensors::make_embree_device()) {}

SimulationRunner::~SimulationRunner() = default;

std::shared_ptr<const robot::RobotModel> SimulationRunner::robot_model(const fs::path& file) const {
  const fs::path resolved = fs::canonical(core::resolve_data_path(file, suite_dir_));
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = models_.find(resolved);
  if (it != models_.end()) return it->second;
  auto model = std::make_shared<const robot::RobotModel>(robot::load_robot(resolved));
  models_.emplace(resolved, model);
  return model;
}

TrialResult SimulationRunner::run(const Trial& trial, const TrialContext& context) const {
  const double trial_cpu0 = thread_cpu_s();
  auto document = load_trial_document(trial);
  const TrialSetup setup = read_setup(document->root());
  document->finish();

  core::Rng rng(trial.seed);
  core::Rng terrain_rng = rng.stream("terrain");
  core::Rng map_rng = rng.stream("map_source");
  core::Rng imu_rng = rng.stream("imu");

  const terrain::TerrainMesh mesh = terrain::generate_terrain(setup.terrain, terrain_rng);
  const terrain::HeightOracle oracle(mesh);

  std::shared_ptr<const robot::RobotModel> shared_model = robot_model(setup.robot.file);
  std::optional<robot::RobotModel> own_model;
  if (setup.robot.mass_scale != 1.0)
    own_model = scaled_model(*shared_model, setup.robot.mass_scale);
  const robot::RobotModel& model = own_model ? *own_model : *shared_model;

  const std::vector<double> zero_joints(model.joints.size(), 0.0);
  const std::vector<core::Pose> X_RL_all = model.link_poses_root(zero_joints);
  const StartPose& start = trial.start;
  const double z = start.z_m
                       ? *start.z_m
                       : start_height(oracle, model, X_RL_all, start.x_m, start.y_m, start.yaw_rad);
  const core::Pose X_WR_start =
      core::make_pose(core::Vec3(start.x_m, start.y_m, z), 0.0, 0.0, start.yaw_rad);

  sim::World world(model, mesh, setup.physics, X_WR_start);

  // The ray scene is built only for LiDAR map sources: the oracle needs no rays.
  std::unique_ptr<sensors::RayScene> scene;
  std::vector<int> scene_links;  // robot link index of each scene link, in the order added
  const core::Pose X_RL =
      model.lidar_link >= 0 ? X_RL_all[model.lidar_link] : core::Pose::Identity();
  if (setup.map_source.type != sensors::MapSourceType::kOracle) {
    scene = std::make_unique<sensors::RayScene>(device_, mesh);
    const std::vector<sensors::RayMesh> meshes = link_meshes(model);
    for (size_t i = 0; i < meshes.size(); ++i) {
      if (meshes[i].triangles.empty()) continue;
      scene_links.push_back(static_cast<int>(i));
      scene->add_robot_link(meshes[i]);
    }
  }
  const sensors::Lidar lidar(setup.lidar, X_RL);
  // The oracle sees the loose debris where the simulation has moved it (set every tick).
  terrain::DebrisHeights debris(mesh.loose_pieces);
  std::unique_ptr<sensors::MapSource> map_source =
      sensors::make_map_source(setup.map_source, lidar, [&oracle, &debris](double x, double y) {
        const double h = oracle.height_at(x, y);
        return debris.empty() ? h : debris.height_at(x, y, h);
      });
  sensors::Imu imu(setup.imu, imu_rng);

  std::unique_ptr<control::CommandSource> command = control::make_command_source(setup.command);
  // The controller's view of the robot (public API types: every controller, built-in, plugin
  // or external, is driven through crawlbench/controller.hpp).
  api::Kinematics kinematics{};
  kinematics.body_length_m = model.config.kinematics.l_b_m;
  kinematics.body_width_m = model.config.kinematics.w_b_m;
  kinematics.flipper_length_m = model.config.kinematics.l_f_m;
  kinematics.flipper_width_m = model.config.kinematics.w_f_m;
  kinematics.pulley_radius_m = model.config.kinematics.r_p_m;
  const core::Vec3 joint_centre_R = flipper_joint_centre_R(model, X_RL_all);
  for (int i = 0; i < 3; ++i) kinematics.joint_centre_R[i] = joint_centre_R[i];

  MetricsConfig metrics_config = trial.metrics;
  metrics_config.robot_mass_kg = world.robot_mass_kg();
  metrics_config.terrain_footprint = terrain_footprint(oracle, horizontal_reach_m(model, X_RL_all));
  MetricsObserver observer(trial.success, metrics_config, context.record_trajectory);

  // A controller that fails (an external child that exits, hangs or prints garbage, a plugin
  // that throws) ends this trial as `error` with its reason; the batch goes on.
  // An external child outlives the trial in its worker's pool; without a worker (a trial run
  // on its own) it ends with the trial.
  hosting::ExternalChildPool trial_children;
  hosting::ExternalChildPool& children =
      context.worker ? context.worker->get<hosting::ExternalChildPool>() : trial_children;
  std::unique_ptr<api::Controller> controller;
  try {
    controller = make_trial_controller(setup, suite_dir_, children);
    controller->reset();
  } catch (const hosting::ControllerError& e) {
    observer.fail(e.what());
    return result_from_observer(observer, context.record_trajectory);
  }

  // What the metrics and a TickObserver may see of the controller's internals: only a
  // built-in's.
  const auto* builtin = dynamic_cast<const hosting::BuiltinController*>(controller.get());
  // What each tick costs (issue 22): the thread's CPU time inside tick(), plus an external
  // controller's child's; the calibration of this worker puts it on the reference machine.
  const auto* external = dynamic_cast<const hosting::ExternalController*>(controller.get());
  CalibrationSampler calibration;
  TickTimer tick_timer(1024);
  bool child_cpu_known = external != nullptr;
  double child_cpu_total_s = 0.0;
  const int steps_per_tick =
      std::max(1, static_cast<int>(std::lround(1.0 / setup.control_rate_hz / world.dt_s())));
  std::vector<core::Pose> X_WL;    // link poses, reused every tick and step
  std::vector<core::Pose> pieces;  // loose pieces' poses, reused every tick
  StepSample sample;  // reused every step: no allocation in the loop once contacts have grown
  api::TickOutput output{};
  control::FlipperArray joint_targets{};
  std::string mode;
  try {
    while (!observer.done()) {
      if (context.should_stop()) {
        if (context.cancelled()) throw std::runtime_error("cancelled");
        observer.fail("wall-clock limit of " + std::to_string(context.wall_time_limit_s) +
                      " s exceeded at simulated time " + std::to_string(world.time_s()) + " s");
        break;
      }
      // One control tick (§4.1): sensors, map source, controller, command.
      const double t = world.time_s();
      const core::Pose X_WR = world.X_WR();
      world.loose_piece_poses_W(pieces);
      debris.set_poses(pieces);
      if (scene) {
        world.link_poses_W(X_WL);
        for (size_t i = 0; i < scene_links.size(); ++i) {
          scene->set_robot_link_pose(static_cast<int>(i), X_WL[scene_links[i]]);
        }
        for (size_t i = 0; i < pieces.size(); ++i)
          scene->set_debris_pose(static_cast<int>(i), pieces[i]);
        scene->commit();
      }
      const core::PointCloud cloud = map_source->update({t, X_WR, scene.get()}, map_rng);
      const sensors::ImuReading reading = imu.read(X_WR, world.twist().w_W, t, imu_rng);
      const std::array<sim::JointState, 4> joints = world.flipper_states();
      api::TickInput input{};
      input.time_s = t;
      // (n x 3) doubles: Eigen's Vector3d is three packed doubles, a std::vector of them one
      // contiguous array.
      static_assert(sizeof(core::Vec3) == 3 * sizeof(double));
      input.cloud_xyz_R = cloud.points_R.empty() ? nullptr : cloud.points_R.front().data();
      input.cloud_size = cloud.points_R.size();
      input.cloud_stamp_s = cloud.stamp_s;
      input.roll_rad = reading.roll_rad;
      input.pitch_rad = reading.pitch_rad;
      for (int i = 0; i < 3; ++i) input.angular_velocity_R[i] = reading.omega_R[i];
      for (int f = 0; f < 4; ++f) {
        input.joint_angles_rad[f] = joints[f].angle_rad;
        input.joint_velocities_radps[f] = joints[f].velocity_radps;
      }
      // The command source steers on the simulation's pose: ideal odometry, documented.
      const control::VelocityCommand velocity = command->command(t, X_WR);
      input.command_v_mps = velocity.v_mps;
      input.command_omega_radps = velocity.omega_radps;
      input.kinematics = &kinematics;
      output = api::TickOutput{};
      try {
        // The child's CPU clock before and after (a plain flag, not std::optional: GCC 12
        // warns of a maybe-uninitialised optional here at -O2).
        double child_cpu0 = 0.0;
        bool child_timed = false;
        if (external) {
          if (const std::optional<double> before = process_cpu_s(external->pid())) {
            child_cpu0 = *before;
            child_timed = true;
          }
        }
        const double cpu0 = thread_cpu_s();
        const auto wall0 = std::chrono::steady_clock::now();
        controller->tick(input, output);
        const auto wall1 = std::chrono::steady_clock::now();
        double cpu_s = thread_cpu_s() - cpu0;
        if (external) {
          const std::optional<double> child_cpu1 = process_cpu_s(external->pid());
          if (child_timed && child_cpu1) {
            cpu_s += *child_cpu1 - child_cpu0;
            child_cpu_total_s += *child_cpu1 - child_cpu0;
          } else {
            child_cpu_known = false;
          }
        }
        tick_timer.add(cpu_s, std::chrono::duration<double>(wall1 - wall0).count());
        calibration.after_tick();
      } catch (const hosting::ControllerError& e) {
        observer.fail(e.what());
        break;
      }
      if (builtin != nullptr && builtin->last_output().introspection.map != nullptr) {
        observer.map_reads(builtin->last_output().introspection.reference.missing_reads,
                           control::kReferenceReadsPerTick);
      }
      if (on_tick_) {
        on_tick_(TickView{trial, t, X_WR, input, output,
                          builtin ? &builtin->last_output() : nullptr, sample});
      }
      for (int f = 0; f < 4; ++f) joint_targets[f] = output.joint_targets_rad[f];
      world.set_flipper_targets(joint_targets);
      world.set_velocity_command(output.has_belt_speed ? output.belt_speed_mps : velocity.v_mps,
                                 velocity.omega_radps);
      mode = output.mode != nullptr ? output.mode : "none";

      for (int k = 0; k < steps_per_tick && !observer.done(); ++k) {
        world.step();
        const sim::Twist twist = world.twist();
        const std::array<sim::JointState, 4> state = world.flipper_states();
        world.link_poses_W(X_WL);
        sample.time_s = world.time_s();
        sample.X_WR = world.X_WR();
        sample.v_WR_W = twist.v_W;
        sample.w_WR_W = twist.w_W;
        sample.p_WCm = centre_of_mass_W(model, X_WL);
        for (int f = 0; f < 4; ++f) {
          sample.joint_angle_rad[f] = state[f].angle_rad;
          sample.joint_target_rad[f] = joint_targets[f];
          sample.joint_torque_Nm[f] = state[f].torque_Nm;
          sample.joint_velocity_radps[f] = state[f].velocity_radps;
        }
        sample.mode = mode;
        if (context.record_trajectory) world.loose_piece_poses_W(sample.loose_piece_poses_W);
        sample.contacts.clear();
        for (const sim::Contact& c : world.contacts()) {
          sample.contacts.push_back({c.part, c.flipper, c.p_W, c.n_W, c.normal_impulse_Ns,
                                     c.link == model.root_link, c.feature});
        }
        observer.observe(sample);
      }
    }
  } catch (const sim::DivergenceError& e) {
    observer.fail(std::string("physics diverged: ") + e.what());
  }
  const sim::EnergyAudit& audit = world.energy_audit();
  observer.audit_energy(
      audit.largest_injection_J(), static_cast<int>(audit.injections().size()),
      audit.injections().empty() ? std::string() : world.describe(audit.injections().front()));
  TrialResult result = result_from_observer(observer, context.record_trajectory);
  result.compute = tick_timer.summary(calibration.result(), child_cpu_known,
                                      thread_cpu_s() - trial_cpu0 + child_cpu_total_s);
  return result;
}

namespace {

/// The mesh and heightmap files a terrain spec (or a piece of a composite one) loads.
template <typename Spec>
void collect_terrain_files(const Spec& spec, std::vector<fs::path>& files) {
  std::visit(
      [&files](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, terrain::CompositeSpec>) {
          for (const terrain::PieceSpec& p : s.pieces) collect_terrain_files(p, files);
        } else if constexpr (std::is_same_v<S, terrain::MeshSpec> ||
                             std::is_same_v<S, terrain::HeightmapSpec>) {
          files.emplace_back(s.file);
        }
      },
      spec);
}

std::vector<fs::path> terrain_files(const terrain::TerrainSpec& spec) {
  std::vector<fs::path> files;
  collect_terrain_files(spec, files);
  return files;
}

/// An external controller's program as the child's exec would find it: a name with a slash
/// relative to its working folder, a bare name on PATH; and the arguments that name files
/// there (a script). A program that cannot be found is left to the start-up to report.
std::vector<fs::path> external_program_files(const std::vector<std::string>& command,
                                             const fs::path& working_dir) {
  std::vector<fs::path> files;
  if (command.empty()) return files;
  std::error_code ec;
  const std::string& program = command.front();
  if (program.find('/') != std::string::npos) {
    const fs::path p = fs::path(program).is_absolute() ? fs::path(program) : working_dir / program;
    if (fs::is_regular_file(p, ec)) files.push_back(p);
  } else if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    for (size_t begin = 0; begin <= dirs.size();) {
      const size_t end = std::min(dirs.find(':', begin), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(begin, end - begin)) / program;
      if (end > begin && fs::is_regular_file(candidate, ec)) {
        files.push_back(fs::canonical(candidate, ec));
        break;
      }
      begin = end + 1;
    }
  }
  for (size_t i = 1; i < command.size(); ++i) {
    const fs::path arg =
        fs::path(command[i]).is_absolute() ? fs::path(command[i]) : working_dir / command[i];
    if (!command[i].empty() && command[i].front() != '-' && fs::is_regular_file(arg, ec)) {
      files.push_back(arg);
    }
  }
  return files;
}

}  // namespace

std::vector<fs::path> SimulationRunner::input_files(const Trial& trial) const {
  auto document = load_trial_document(trial);
  const TrialSetup setup = read_setup(document->root());
  document->finish();
  std::vector<fs::path> files = terrain_files(setup.terrain);
  const fs::path robot_yaml = fs::canonical(core::resolve_data_path(setup.robot.file, suite_dir_));
  files.push_back(robot_yaml);
  const std::shared_ptr<const robot::RobotModel> model = robot_model(setup.robot.file);
  if (model->has_robot_config) files.push_back(robot_yaml.parent_path() / model->config.urdf);
  for (const robot::Link& link : model->links) {
    for (const robot::CollisionShape& shape : link.collisions) {
      if (!shape.source.empty()) files.emplace_back(shape.source);
    }
  }
  if (setup.controller) {
    if (const auto* plugin = std::get_if<hosting::PluginSpec>(&setup.controller->params)) {
      files.push_back(core::resolve_data_path(plugin->path, suite_dir_));
    } else if (const auto* external =
                   std::get_if<hosting::ExternalSpec>(&setup.controller->params)) {
      for (const fs::path& f : external_program_files(external->command, fs::absolute(suite_dir_)))
        files.push_back(f);
    }
  }
  return files;
}

void check_trial_setup(const Trial& trial, const fs::path& suite_dir) {
  auto document = load_trial_document(trial);
  const TrialSetup setup = read_setup(document->root());
  document->finish();
  // The files the run would load: a terrain's mesh or heightmap (read now, not only found),
  // and the robot (robot.yaml, its URDF and meshes).
  if (!terrain_files(setup.terrain).empty()) {
    core::Rng rng(trial.seed);
    core::Rng terrain_rng = rng.stream("terrain");
    try {
      terrain::generate_terrain(setup.terrain, terrain_rng);
    } catch (const std::exception& e) {
      throw core::InputError("trial " + trial.id + ": terrain: " + e.what());
    }
  }
  try {
    robot::load_robot(core::resolve_data_path(setup.robot.file, suite_dir));
  } catch (const std::exception& e) {
    throw core::InputError("trial " + trial.id + ": robot: " + e.what());
  }
  if (!setup.controller ||
      (!std::holds_alternative<hosting::PluginSpec>(setup.controller->params) &&
       !std::holds_alternative<hosting::ExternalSpec>(setup.controller->params))) {
    return;
  }
  try {
    hosting::ExternalChildPool children;  // a check's child ends with the check
    make_trial_controller(setup, suite_dir, children)->reset();
  } catch (const std::exception& e) {
    throw core::InputError("trial " + trial.id + ": controller: " + e.what());
  }
}

RunnerFactory simulation_runner_factory(TickObserver on_tick) {
  return [on_tick](const SuiteSpec& suite) -> std::unique_ptr<TrialRunner> {
    return std::make_unique<SimulationRunner>(fs::absolute(suite.file).parent_path(), on_tick);
  };
}

}  // namespace crawlbench::runner
