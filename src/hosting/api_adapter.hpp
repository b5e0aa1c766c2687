#pragma once
/// The bridge between the control layer and the public controller API
/// (src/api/crawlbench/controller.hpp): the built-in controllers wrapped as api::Controller,
/// the checks every controller's output passes, and plugin parameters read from YAML.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "control/controller.hpp"
#include "core/config_reader.hpp"
#include "crawlbench/controller.hpp"

namespace crawlbench::hosting {

/// A controller failed during a trial (a plugin threw, an external process died, hung or
/// answered garbage, an output was not finite). The runner ends that trial as `error` with
/// what() as its message; other trials go on.
class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A `params:` block passed through to a plugin or an external controller.
struct ControllerParams {
  std::string json = "{}";  ///< the block as a JSON object
  /// Flattened scalars ("a.b", "list.0"), in document order, values as written.
  std::vector<std::pair<std::string, std::string>> flat;
};
/// Reads any YAML map (or nothing) as ControllerParams; every key is accepted (the plugin
/// checks its own). Scalars that read as numbers or true/false become JSON numbers/booleans.
ControllerParams read_controller_params(const core::ConfigNode& node);

/// api::Kinematics from the control layer's.
api::Kinematics to_api(const control::Kinematics& k);
/// control::Kinematics from the API's.
control::Kinematics from_api(const api::Kinematics& k);

/// Throws ControllerError when a target is not finite, the belt speed is not finite or the
/// mode label is not 1-63 printable ASCII characters. `who` names the controller.
void check_output(const api::TickOutput& output, const std::string& who);

/// The extent of the elevation grid given to controllers that ask for it
/// (`elevation_map:` in a plugin or external controller block). Defaults: the paper's map
/// (Table 1: ±0.8 × ±0.4 m at 0.04 m).
struct ElevationMapParams {
  double half_length_x_m = 0.8;  ///< the grid spans ±this in x of B, m, in (0, 10]
  double half_width_y_m = 0.4;   ///< the grid spans ±this in y of B, m, in (0, 10]
  double resolution_m = 0.04;    ///< cell edge, m, in [0.005, 1]
};
/// Reads an `elevation_map:` block (every key optional).
ElevationMapParams read_elevation_map_params(const core::ConfigNode& node);

/// Builds api::ElevationMap from a tick's cloud, with buffers reused tick to tick. Cells are
/// centred on B's origin: 2·round(half/resolution)+1 per axis (as perception's GridMap).
class ElevationMapBuilder {
 public:
  explicit ElevationMapBuilder(ElevationMapParams params = {});
  /// The grid of `input`'s cloud (roll, pitch and the joint centre from `input`), or null when
  /// the tick has no cloud. Valid until the next call.
  const api::ElevationMap* build(const api::TickInput& input);

 private:
  ElevationMapParams params_;
  std::vector<double> heights_;
  api::ElevationMap map_{};
};

/// A built-in controller (control::FlipperController) behind the public API, so that the
/// runner drives every controller the same way. The cloud is copied into a buffer reused
/// across ticks (the built-ins take core::PointCloud); the control bench measures the cost.
class BuiltinController final : public api::Controller {
 public:
  explicit BuiltinController(std::unique_ptr<control::FlipperController> inner);
  const char* name() const override { return name_.c_str(); }
  void reset() override { inner_->reset(); }
  void tick(const api::TickInput& input, api::TickOutput& output) override;
  /// The wrapped controller's last full output (introspection included).
  const control::ControlOutput& last_output() const { return last_; }

 private:
  std::unique_ptr<control::FlipperController> inner_;
  std::string name_;
  core::PointCloud cloud_;  // reused: no allocation once it has grown
  control::ControlOutput last_;
};

}  // namespace crawlbench::hosting
