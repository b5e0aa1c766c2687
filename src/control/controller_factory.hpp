#pragma once
/// Controllers and command sources by name: the config reader for `kind: controller` files,
/// the factory, and the layer's catalog for `crawlbench list`.

#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "control/baselines.hpp"
#include "control/controller.hpp"
#include "control/kanazawa_params.hpp"
#include "core/catalog.hpp"
#include "core/config_reader.hpp"

namespace crawlbench::control {

/// A controller's type and parameters, as read from a `kind: controller` config.
struct ControllerConfig {
  std::string type = "kanazawa2025";  ///< one of controller_types()
  /// KanazawaParams for kanazawa2025 and synchronized_2d.
  std::variant<KanazawaParams, FixedParams, ImuLevelingParams> params;
};

/// "kanazawa2025", "synchronized_2d", "fixed", "imu_leveling".
const std::vector<std::string>& controller_types();

/// Reads a controller config: `type:` (required) and that type's keys; `kind:` is accepted.
/// A suite's overrides are merged into the YAML before this is called.
ControllerConfig read_controller_config(const core::ConfigNode& root);

/// A fresh controller (one per trial).
std::unique_ptr<FlipperController> make_controller(const ControllerConfig& config);
/// A controller of the given type with its default parameters; throws core::InputError for an
/// unknown name (with a suggestion).
std::unique_ptr<FlipperController> make_controller(std::string_view type);

/// What this layer offers by name: controllers and command sources.
core::Catalog catalog();

}  // namespace crawlbench::control
