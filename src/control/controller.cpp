#include "control/controller.hpp"

namespace crawlbench::control {

std::string_view flipper_name(Flipper f) {
  switch (f) {
    case Flipper::kLF:
      return "LF";
    case Flipper::kLB:
      return "LB";
    case Flipper::kRF:
      return "RF";
    case Flipper::kRB:
      return "RB";
  }
  return "?";
}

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
