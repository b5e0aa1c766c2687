#include "control/controller.hpp"

#include "core/robot_part.hpp"

namespace crawlbench::control {

std::string_view flipper_name(Flipper f) { return core::kFlipperNames[static_cast<size_t>(f)]; }

std::string_view mode_name(Mode mode) {
  switch (mode) {
    case Mode::kNone:
      return "none";
    case Mode::kDriving:
      return "driving";
    case Mode::kTraversing:
      return "traversing";
  }
  return "?";
}

}  // namespace crawlbench::control
