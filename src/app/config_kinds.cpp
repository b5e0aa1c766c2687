#include "app/config_kinds.hpp"

#include "control/kanazawa_params.hpp"

namespace crawlbench::app {
namespace {

void check_controller(const core::ConfigNode& root) {
  static const std::vector<std::string> kTypes = {"kanazawa2025"};
  std::string type;
  if (!root.require("type")) return;
  root.read_choice("type", type, kTypes);
  if (type == "kanazawa2025") control::read_kanazawa_params(root);
}

}  // namespace

const std::vector<ConfigKind>& config_kinds() {
  static const std::vector<ConfigKind> kinds = {
      {"controller", "a flipper controller and its parameters",
       "configs/controllers/kanazawa2025.yaml", check_controller},
  };
  return kinds;
}

}  // namespace crawlbench::app
