#include "hosting/controller_factory.hpp"

#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"

namespace crawlbench::hosting {

using control::FixedParams;
using control::FlipperPose;
using control::KanazawaParams;

namespace {

std::string config_path(const std::string& name) {
  return std::string(CRAWLBENCH_SOURCE_DIR) + "/configs/controllers/" + name + ".yaml";
}

TEST(ControllerConfig, EveryShippedConfigReadsAndMakesItsController) {
  for (const std::string& type : controller_types()) {
    const ControllerConfig config =
        core::read_config_file(config_path(type), read_controller_config);
    EXPECT_EQ(config.type, type);
    const auto controller = make_controller(config);
    EXPECT_EQ(controller->name(), type);
  }
}

TEST(ControllerConfig, ShippedKanazawaFileEqualsTheDefaults) {
  const ControllerConfig config =
      core::read_config_file(config_path("kanazawa2025"), read_controller_config);
  const auto& p = std::get<KanazawaParams>(config.params);
  const KanazawaParams d;
  EXPECT_EQ(p.grid_map.voxel_size_m, d.grid_map.voxel_size_m);
  EXPECT_EQ(p.grid_map.median_kernel, d.grid_map.median_kernel);
  EXPECT_EQ(p.pose_control.search_min_length_m, d.pose_control.search_min_length_m);
  EXPECT_EQ(p.pose_control.contact_tolerance_m, d.pose_control.contact_tolerance_m);
  EXPECT_EQ(p.pose_control.smooth_in_traversing, d.pose_control.smooth_in_traversing);
  EXPECT_EQ(p.pose_control.flipper_pose, d.pose_control.flipper_pose);
  EXPECT_NEAR(p.pose_control.search_upper_bound_rad, d.pose_control.search_upper_bound_rad, 1e-12);
  EXPECT_EQ(p.kinematics.joint_centre_R, d.kinematics.joint_centre_R);
}

TEST(ControllerConfig, OverridesAndErrors) {
  const auto read = [](const std::string& text) {
    return core::read_config_string(text, "t.yaml", read_controller_config);
  };
  const ControllerConfig c = read(
      "kind: controller\ntype: kanazawa2025\npose_control: {mode_min_dwell_s: 0.5, flipper_pose: "
      "measured}\nkinematics: {joint_centre_R_m: [0, 0, -0.05]}\n");
  const auto& p = std::get<KanazawaParams>(c.params);
  EXPECT_EQ(p.pose_control.mode_min_dwell_s, 0.5);
  EXPECT_EQ(p.pose_control.flipper_pose, FlipperPose::kMeasured);
  EXPECT_EQ(p.kinematics.joint_centre_R.z(), -0.05);
  EXPECT_THROW(read("type: kanazawa2026\n"), core::ConfigError);
  EXPECT_THROW(read("grid_map: {traverse_threshold_m: 0.05}\n"), core::ConfigError);  // no type
  EXPECT_THROW(read("type: kanazawa2025\npose_control: {mode_hysteresis_m: 0.06}\n"),
               core::ConfigError);
  EXPECT_THROW(read("type: kanazawa2025\npose_control: {flipper_pose: ideal}\n"),
               core::ConfigError);
  EXPECT_THROW(read("type: fixed\nangles_deg: [0, 0, 80, 0]\n"), core::ConfigError);
  EXPECT_THROW(read("type: fixed\nangles_deg: [0, 0, 0]\n"), core::ConfigError);
  EXPECT_THROW(read("type: imu_leveling\nnominal_deg: 75\n"), core::ConfigError);
  const ControllerConfig f = read("type: fixed\nangles_deg: [10, -20, 30, -40]\n");
  EXPECT_NEAR(std::get<FixedParams>(f.params).angles_rad[3], core::deg_to_rad(-40), 1e-12);
}

TEST(ControllerFactory, ByNameWithDefaultsAndSuggestions) {
  EXPECT_EQ(make_controller("kanazawa2025")->name(), "kanazawa2025");
  EXPECT_EQ(make_controller("imu_leveling")->name(), "imu_leveling");
  try {
    make_controller("kanazawa2024");
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'kanazawa2025'"), std::string::npos);
  }
}

TEST(Catalog, ListsEveryControllerAndCommandSource) {
  std::set<std::string> controllers, commands;
  for (const core::CatalogEntry& e : catalog()) {
    if (e.category == "controller") controllers.insert(e.name);
    if (e.category == "command source") commands.insert(e.name);
    EXPECT_FALSE(e.description.empty());
  }
  std::set<std::string> expected(controller_types().begin(), controller_types().end());
  expected.insert({"plugin", "external"});  // the user's own, through the public API
  EXPECT_EQ(controllers, expected);
  EXPECT_EQ(commands, (std::set<std::string>{"constant", "schedule", "pure_pursuit"}));
}

ControllerConfig read_inline(const std::string& yaml) {
  auto document = core::ConfigDocument::load_string(yaml, "inline");
  ControllerConfig config = read_controller_config(document->root());
  document->finish();
  return config;
}

TEST(ControllerConfig, PluginBlockPassesItsParamsThroughAsJsonAndFlatPairs) {
  const ControllerConfig config = read_inline(
      "plugin: lib/libmine.so\ncontrol_rate_hz: 10\n"
      "params: {gain: 1.5, name: \"x y\", on: true, angles: [1, -2.5], nested: {k: 3}}\n");
  EXPECT_EQ(config.type, "plugin");
  EXPECT_EQ(config.control_rate_hz, 10.0);
  const auto& spec = std::get<PluginSpec>(config.params);
  EXPECT_EQ(spec.path, "lib/libmine.so");
  EXPECT_EQ(spec.params.json,
            R"({"gain":1.5,"name":"x y","on":true,"angles":[1,-2.5],"nested":{"k":3}})");
  using Pairs = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(spec.params.flat, (Pairs{{"gain", "1.5"},
                                     {"name", "x y"},
                                     {"on", "true"},
                                     {"angles.0", "1"},
                                     {"angles.1", "-2.5"},
                                     {"nested.k", "3"}}));
}

TEST(ControllerConfig, CommandBlockReadsTheExternalSpec) {
  const ControllerConfig config =
      read_inline("command: [python3, mine.py, --fast]\ntick_timeout_s: 0.25\n");
  EXPECT_EQ(config.type, "external");
  const auto& spec = std::get<ExternalSpec>(config.params);
  EXPECT_EQ(spec.command, (std::vector<std::string>{"python3", "mine.py", "--fast"}));
  EXPECT_EQ(spec.tick_timeout_s, 0.25);
  EXPECT_EQ(spec.startup_timeout_s, 10.0);
  EXPECT_EQ(spec.params.json, "{}");
}

TEST(ControllerConfig, BadUserControllerBlocksAreRefusedWithTheirKey) {
  EXPECT_THROW(read_inline("plugin: a.so\ncommand: [x]\n"), core::ConfigError);
  EXPECT_THROW(read_inline("command: []\n"), core::ConfigError);
  EXPECT_THROW(read_inline("command: [x]\ntick_timeout_s: 0\n"), core::ConfigError);
  EXPECT_THROW(read_inline("plugin: a.so\ntype: fixed\n"), core::ConfigError);
  EXPECT_THROW(read_inline("plugin: a.so\nparams: [1, 2]\n"), core::ConfigError);
  EXPECT_THROW(read_inline("plugin: a.so\nparms: {}\n"), core::ConfigError);  // misspelt
  try {
    read_inline("command: [x]\ntick_timeout_s: -1\n");
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tick_timeout_s"), std::string::npos) << e.what();
  }
}

TEST(InstantiateController, BuiltinsGoThroughThePublicInterface) {
  ExternalChildPool children;
  for (const std::string& type : controller_types()) {
    ControllerConfig config = core::read_config_file(config_path(type), read_controller_config);
    std::unique_ptr<api::Controller> controller = instantiate_controller(config, children);
    EXPECT_EQ(std::string(controller->name()), type);
  }
}

}  // namespace
}  // namespace crawlbench::hosting
