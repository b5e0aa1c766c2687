// The plugin loader on the example plugin (tests/examples/plugin/leveling_plugin.cpp, built
// here as a module) and on a plugin built against another API version.

#include "hosting/plugin_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/baselines.hpp"
#include "core/error.hpp"

namespace crawlbench::hosting {

using control::ImuLevelingController;
using control::ImuLevelingParams;
using control::Kinematics;
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

ControllerParams params_of(std::vector<std::pair<std::string, std::string>> flat) {
  ControllerParams p;
  p.flat = std::move(flat);
  return p;
}

TEST(PluginController, ExamplePluginMatchesTheBuiltinImuLevelingBitForBit) {
  auto library = PluginLibrary::open(LEVELING_PLUGIN);
  PluginController plugin(library, params_of({{"gain_per_s", "2.5"}, {"deadband_deg", "1"}}));
  EXPECT_STREQ(plugin.name(), "leveling_plugin");
  ImuLevelingParams p;
  p.gain_per_s = 2.5;
  p.deadband_rad = core::deg_to_rad(1.0);
  BuiltinController builtin(std::make_unique<ImuLevelingController>(p));
  const api::Kinematics k = to_api(Kinematics{});
  for (int trial = 0; trial < 2; ++trial) {
    plugin.reset();
    builtin.reset();
    for (int i = 0; i < 100; ++i) {
      api::TickInput in{};
      in.time_s = 0.05 * i;
      in.roll_rad = 0.2 * std::sin(0.3 * i);
      in.pitch_rad = -0.3 + 0.01 * i;
      in.kinematics = &k;
      api::TickOutput a{}, b{};
      plugin.tick(in, a);
      builtin.tick(in, b);
      for (int f = 0; f < 4; ++f) ASSERT_EQ(a.joint_targets_rad[f], b.joint_targets_rad[f]);
    }
  }
}

TEST(PluginController, RefusesMisspeltOrBadParamsWithThePluginsMessage) {
  auto library = PluginLibrary::open(LEVELING_PLUGIN);
  EXPECT_NE(error_of([&] {
              PluginController c(library, params_of({{"gian_per_s", "2"}}));
            }).find("unknown parameter 'gian_per_s'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              PluginController c(library, params_of({{"gain_per_s", "fast"}}));
            }).find("parameter 'gain_per_s' must be a number (got 'fast')"),
            std::string::npos);
}

TEST(PluginLibrary, RefusesAnotherApiVersionNamingBoth) {
  const std::string message = error_of([] { PluginLibrary::open(WRONG_VERSION_PLUGIN); });
  EXPECT_NE(message.find("was built against controller API version 99; this crawlbench speaks "
                         "version 1"),
            std::string::npos)
      << message;
}

TEST(PluginLibrary, RefusesAFileThatIsNotALoadableLibrary) {
  const std::string message = error_of([] { PluginLibrary::open("/nonexistent/libmine.so"); });
  EXPECT_NE(message.find("cannot load it"), std::string::npos) << message;
}

}  // namespace
}  // namespace crawlbench::hosting
