#include "hosting/controller_factory.hpp"

#include "control/kanazawa_controller.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace crawlbench::hosting {

using control::FixedController;
using control::FixedParams;
using control::FlipperController;
using control::ImuLevelingController;
using control::ImuLevelingParams;
using control::KanazawaController;
using control::KanazawaParams;
using control::read_fixed_params;
using control::read_imu_leveling_params;
using control::read_kanazawa_params;

const std::vector<std::string>& controller_types() {
  static const std::vector<std::string> kTypes = {"kanazawa2025", "synchronized_2d", "fixed",
                                                  "imu_leveling"};
  return kTypes;
}

ControllerConfig read_controller_config(const core::ConfigNode& root) {
  ControllerConfig config;
  root.allow("kind");
  if (root.has("plugin") || root.has("command")) {
    const bool plugin = root.has("plugin");
    config.type = plugin ? "plugin" : "external";
    if (plugin && root.has("command"))
      root.error_at("command", "give plugin: or command:, not both");
    if (root.has("type")) root.error_at("type", "a " + config.type + " controller takes no type:");
    root.read("control_rate_hz", config.control_rate_hz, core::Range::left_open(0.0, 1000.0));
    if (plugin) {
      PluginSpec spec;
      std::string path;
      root.read("plugin", path);
      if (path.empty()) root.error_at("plugin", "must be the path of a shared library");
      spec.path = path;
      spec.params = read_controller_params(root.child("params"));
      spec.elevation_map = read_elevation_map_params(root.child("elevation_map"));
      config.params = std::move(spec);
    } else {
      config.params = read_external_spec(root);
    }
    return config;
  }
  if (!root.require("type")) return config;
  root.read_choice("type", config.type, controller_types());
  if (config.type == "fixed") {
    config.params = read_fixed_params(root);
  } else if (config.type == "imu_leveling") {
    config.params = read_imu_leveling_params(root);
  } else {
    config.params = read_kanazawa_params(root);
  }
  return config;
}

std::unique_ptr<FlipperController> make_controller(const ControllerConfig& config) {
  if (std::holds_alternative<PluginSpec>(config.params) ||
      std::holds_alternative<ExternalSpec>(config.params)) {
    throw core::InputError("a " + config.type +
                           " controller is built with instantiate_controller(), not as a built-in");
  }
  if (const auto* p = std::get_if<FixedParams>(&config.params)) {
    return std::make_unique<FixedController>(*p);
  }
  if (const auto* p = std::get_if<ImuLevelingParams>(&config.params)) {
    return std::make_unique<ImuLevelingController>(*p);
  }
  const auto& p = std::get<KanazawaParams>(config.params);
  return std::make_unique<KanazawaController>(p, config.type == "synchronized_2d"
                                                     ? KanazawaController::Variant::kSynchronized2d
                                                     : KanazawaController::Variant::kFull);
}

std::unique_ptr<FlipperController> make_controller(std::string_view type) {
  ControllerConfig config;
  config.type = std::string(type);
  if (type == "fixed") {
    config.params = FixedParams{};
  } else if (type == "imu_leveling") {
    config.params = ImuLevelingParams{};
  } else if (type == "kanazawa2025" || type == "synchronized_2d") {
    config.params = KanazawaParams{};
  } else {
    std::string message = "unknown controller '" + std::string(type) + "'";
    if (auto close = core::closest_match(type, controller_types())) {
      message += "; did you mean '" + *close + "'?";
    }
    throw core::InputError(message + " (choices: " + core::join_or(controller_types()) + ")");
  }
  return make_controller(config);
}

std::unique_ptr<api::Controller> instantiate_controller(const ControllerConfig& config,
                                                        ExternalChildPool& children) {
  if (const auto* p = std::get_if<PluginSpec>(&config.params)) {
    return std::make_unique<PluginController>(PluginLibrary::open(p->path), p->params,
                                              p->elevation_map);
  }
  if (const auto* p = std::get_if<ExternalSpec>(&config.params)) {
    return std::make_unique<ExternalController>(*p, children);
  }
  return std::make_unique<BuiltinController>(make_controller(config));
}

core::Catalog catalog() {
  return {
      {"controller", "kanazawa2025",
       "Kanazawa, Sato, Morita 2025: 2.5D map layers, traversing/driving body pose, flipper "
       "contact search (Algorithm 1)"},
      {"controller", "synchronized_2d",
       "the conventional approach: centre-line terrain profile, left and right flippers "
       "synchronised, no roll control"},
      {"controller", "fixed", "constant flipper angles (angles_deg, LF LB RF RB)"},
      {"controller", "imu_leveling", "posture from the IMU alone: flippers level pitch and roll"},
      {"controller", "plugin",
       "your own: {plugin: libmine.so, params: {...}}, a shared library built against "
       "crawlbench/controller.hpp"},
      {"controller", "external",
       "your own: {command: [python3, mine.py], params: {...}}, a program speaking JSON lines "
       "on stdin/stdout"},
      {"command source", "constant", "a constant (v, omega)"},
      {"command source", "schedule", "piecewise constant (v, omega) segments in time"},
      {"command source", "pure_pursuit",
       "pure pursuit along waypoints (or to a goal) from the odometry pose estimate"},
  };
}

}  // namespace crawlbench::hosting
