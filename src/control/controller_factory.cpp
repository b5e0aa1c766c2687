#include "control/controller_factory.hpp"

#include "control/kanazawa_controller.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace crawlbench::control {

const std::vector<std::string>& controller_types() {
  static const std::vector<std::string> kTypes = {"kanazawa2025", "synchronized_2d", "fixed",
                                                  "imu_leveling"};
  return kTypes;
}

ControllerConfig read_controller_config(const core::ConfigNode& root) {
  ControllerConfig config;
  root.allow("kind");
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
      {"command source", "constant", "a constant (v, omega)"},
      {"command source", "schedule", "piecewise constant (v, omega) segments in time"},
      {"command source", "pure_pursuit",
       "pure pursuit along waypoints (or to a goal) from the odometry pose estimate"},
  };
}

}  // namespace crawlbench::control
