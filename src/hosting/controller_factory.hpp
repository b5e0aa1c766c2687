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
#include "hosting/external_controller.hpp"
#include "hosting/plugin_controller.hpp"

namespace crawlbench::hosting {

/// A controller's type and parameters, as read from a `kind: controller` config.
struct ControllerConfig {
  /// One of controller_types(), or "plugin" (`plugin:` given) or "external" (`command:`).
  std::string type = "kanazawa2025";
  /// KanazawaParams for kanazawa2025 and synchronized_2d.
  std::variant<control::KanazawaParams, control::FixedParams, control::ImuLevelingParams,
               PluginSpec, ExternalSpec>
      params;
  /// Control ticks per second for plugins and external controllers (`control_rate_hz`, in
  /// (0, 1000], default 20 as Section 5); the built-ins have their own (pose_control).
  double control_rate_hz = 20.0;
};

/// "kanazawa2025", "synchronized_2d", "fixed", "imu_leveling".
const std::vector<std::string>& controller_types();

/// Reads a controller config: `type:` (required) and that type's keys; or `plugin: PATH` with
/// `params:`; or `command: [program, args...]` with `params:`, `tick_timeout_s`,
/// `startup_timeout_s`; `kind:` is accepted. A suite's overrides are merged into the YAML
/// before this is called.
ControllerConfig read_controller_config(const core::ConfigNode& root);

/// A fresh controller (one per trial).
std::unique_ptr<control::FlipperController> make_controller(const ControllerConfig& config);
/// A controller of the given type with its default parameters; throws core::InputError for an
/// unknown name (with a suggestion).
std::unique_ptr<control::FlipperController> make_controller(std::string_view type);

/// A fresh controller behind the public API (one per trial): the built-ins wrapped in
/// BuiltinController, plugins loaded (PluginLibrary::open; a relative path is taken as given,
/// the runner resolves it first), external controllers on a child from `children` (the
/// worker's pool, which must outlive the controller).
/// Throws core::InputError for a plugin that cannot be used, ControllerError when an external
/// child cannot be started or fails its handshake.
std::unique_ptr<api::Controller> instantiate_controller(const ControllerConfig& config,
                                                        ExternalChildPool& children);

/// What this layer offers by name: controllers and command sources.
core::Catalog catalog();

}  // namespace crawlbench::hosting
