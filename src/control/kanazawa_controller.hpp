#pragma once
/// The flipper controller of Kanazawa, Sato, Morita 2025 (§4): terrain processing, mode
/// selection, body pose target and flipper contact search, and its `synchronized_2d` variant.

#include "control/controller.hpp"
#include "control/kanazawa_params.hpp"
#include "perception/terrain_map.hpp"

namespace crawlbench::control {

/// The paper's controller. `kSynchronized2d` is the conventional approach the paper argues
/// against (§2.3), built from the same parts: the terrain is reduced to its profile along the
/// centre line (h_elev of the centre row copied across the map before the filters), the roll
/// target is 0, and the left and right flippers of each pair get the same angle (the left one's,
/// searched with no roll and no yaw, which on the extruded map is the centre line's).
class KanazawaController final : public FlipperController {
 public:
  enum class Variant { kFull, kSynchronized2d };

  explicit KanazawaController(KanazawaParams params, Variant variant = Variant::kFull);

  std::string_view name() const override;
  ControlOutput tick(const ControlInput& input) override;
  void reset() override;

  const KanazawaParams& params() const { return params_; }

 private:
  Mode select_mode(const perception::GridMap& map, const ReferencePoints& reference, double time_s);

  KanazawaParams params_;
  Variant variant_;
  perception::MapBuilder map_builder_;  ///< buffers reused every tick
  // Per-trial state.
  bool started_ = false;
  double pitch_prev_ = 0.0;  ///< θ_prev of Eq. 22
  double roll_prev_ = 0.0;   ///< φ_prev of Eq. 23
  Mode mode_ = Mode::kDriving;
  double mode_since_s_ = 0.0;
  std::optional<ControlOutput> last_output_;
};

}  // namespace crawlbench::control
