#include "batch/distributions.hpp"

#include <gtest/gtest.h>

#include <set>

namespace crawlbench::batch {

namespace {

YAML::Node parse(const char* text) { return YAML::Load(text); }

std::string check(const std::string& text) {
  try {
    core::read_config_string(text, "t.yaml", [](core::ConfigNode root) {
      check_distributions(root);
      return 0;
    });
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Distributions, ResolvesEveryKindIntoAPlainTree) {
  const YAML::Node tree = parse(R"(
robot: {mass_kg: {uniform: [40, 50]}, friction: {normal: [0.8, 0.1], clip: [0.5, 1.1]}}
terrain: {type: step, height_m: {grid: [0.2, 0.3, 0.4]}, seed: {int: [1, 6]}}
sensor: {noise: {choice: [low, high]}}
)");
  const Resolution r = resolve_parameters(tree, 1, 1234);
  EXPECT_FALSE(is_distribution(r.tree["robot"]["mass_kg"]));
  const double mass = r.tree["robot"]["mass_kg"].as<double>();
  EXPECT_GE(mass, 40.0);
  EXPECT_LT(mass, 50.0);
  const double mu = r.tree["robot"]["friction"].as<double>();
  EXPECT_GE(mu, 0.5);
  EXPECT_LE(mu, 1.1);
  EXPECT_EQ(r.tree["terrain"]["height_m"].as<double>(), 0.3);  // grid point 1
  const int seed = r.tree["terrain"]["seed"].as<int>();
  EXPECT_GE(seed, 1);
  EXPECT_LE(seed, 6);
  const std::string noise = r.tree["sensor"]["noise"].as<std::string>();
  EXPECT_TRUE(noise == "low" || noise == "high");
  ASSERT_EQ(r.parameters.size(), 5u);
  EXPECT_EQ(r.parameters[0].key_path, "robot.mass_kg");
  EXPECT_EQ(r.parameters[2].key_path, "terrain.height_m");
  EXPECT_EQ(r.parameters[2].kind, "grid");
  // The input is not changed.
  EXPECT_TRUE(is_distribution(tree["robot"]["mass_kg"]));
}

TEST(Distributions, SameSeedSameDrawsAndAddingAParameterChangesNoOtherDraw) {
  const YAML::Node a = parse("x: {uniform: [0, 1]}\ny: {normal: [0, 1]}\n");
  const YAML::Node b = parse("w: {uniform: [0, 1]}\nx: {uniform: [0, 1]}\ny: {normal: [0, 1]}\n");
  const Resolution ra = resolve_parameters(a, 0, 99);
  const Resolution ra2 = resolve_parameters(a, 0, 99);
  const Resolution rb = resolve_parameters(b, 0, 99);
  EXPECT_EQ(emit_yaml(ra.tree), emit_yaml(ra2.tree));
  EXPECT_EQ(ra.tree["x"].as<std::string>(), rb.tree["x"].as<std::string>());
  EXPECT_EQ(ra.tree["y"].as<std::string>(), rb.tree["y"].as<std::string>());
  EXPECT_NE(ra.tree["x"].as<std::string>(),
            resolve_parameters(a, 0, 100).tree["x"].as<std::string>());
}

TEST(Distributions, UniformDrawsCoverTheRangeAndNothingElse) {
  const YAML::Node t = parse("x: {int: [2, 4]}\n");
  std::set<int> seen;
  for (uint64_t seed = 0; seed < 200; ++seed)
    seen.insert(resolve_parameters(t, 0, seed).tree["x"].as<int>());
  EXPECT_EQ(seen, (std::set<int>{2, 3, 4}));
}

TEST(Distributions, GridsFormACartesianProductLastAxisFastest) {
  const YAML::Node t = parse("a: {grid: [1, 2]}\nb: [{grid: [x, y, z]}]\n");
  const auto axes = find_grid_axes(t);
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[1].key_path, "b[0]");
  EXPECT_EQ(grid_point_count(axes), 6u);
  std::set<std::string> points;
  for (size_t g = 0; g < 6; ++g) {
    const YAML::Node r = resolve_parameters(t, g, 0).tree;
    points.insert(r["a"].as<std::string>() + r["b"][0].as<std::string>());
  }
  EXPECT_EQ(points.size(), 6u);
  const YAML::Node r4 = resolve_parameters(t, 4, 0).tree;  // a index 1, b index 1
  EXPECT_EQ(r4["a"].as<int>(), 2);
  EXPECT_EQ(r4["b"][0].as<std::string>(), "y");
}

TEST(Distributions, StrictChecksReportFileLineColumnAndKeyPath) {
  EXPECT_EQ(check("a: {uniform: [0, 1]}\nb: {grid: [1, 2]}\nc: plain\n"), "");
  const std::string bad = check("robot:\n  mass_kg: {uniform: [5, 1]}\n");
  EXPECT_NE(bad.find("t.yaml:2:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("robot.mass_kg.uniform"), std::string::npos) << bad;
  EXPECT_NE(check("x: {normal: [0, -1]}\n").find("sigma >= 0"), std::string::npos);
  EXPECT_NE(check("x: {int: [0.5, 2]}\n").find("integer"), std::string::npos);
  EXPECT_NE(check("x: {choice: []}\n").find("non-empty"), std::string::npos);
  EXPECT_NE(check("x: {uniform: [0, 1], clip: [0, 1]}\n").find("unknown key 'clip'"),
            std::string::npos);
  EXPECT_NE(check("x: {uniform: [0, 1], grid: [1]}\n").find("one distribution"), std::string::npos);
}

TEST(Distributions, FormatDoubleRoundTripsShortest) {
  EXPECT_EQ(format_double(0.2), "0.2");
  EXPECT_EQ(std::stod(format_double(0.1 + 0.2)), 0.1 + 0.2);
}

}  // namespace
}  // namespace crawlbench::batch
