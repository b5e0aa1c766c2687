#include "batch/suite.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <set>

#include "batch/selection.hpp"
#include "core/rng.hpp"

namespace crawlbench::batch {

namespace {

namespace fs = std::filesystem;

class SuiteFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_suite_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "suites");
    fs::create_directories(dir_ / "terrains");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const fs::path& file) {
    try {
      read_suite_file(file);
    } catch (const core::ConfigError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

constexpr const char* kDefaults = R"(kind: suite
seed: 7
robot: {mass_kg: 47}
controller: {name: kanazawa2025}
success:
  goal: {x_min_m: 2.0}
  time_limit_s: 30
  tilt_limit_deg: 80
  stuck: {distance_m: 0.05, window_s: 5}
statistics: {confidence: 0.95, reliability_confidence: 0.9}
gate:
  rules:
    - {scenarios: "step_*", min_success_rate: 0.8, max_errors: 0}
)";

TEST_F(SuiteFiles, IncludesMergeAndScenariosExpandWithGrids) {
  write("suites/defaults.yaml", kDefaults);
  write("terrains/step.yaml", "type: step\nheight_m: {grid: [0.2, 0.3]}\n");
  const fs::path suite = write("suites/main.yaml", R"(kind: suite
name: demo
include: [defaults.yaml]
robot: {mass_kg: {uniform: [45, 50]}}
scenarios:
  - name: step_a
    terrain: step
    trials: 3
    start: {x_m: 0, yaw_deg: {uniform: [-5, 5]}}
  - name: rubble
    terrain: {type: rubble, density: {uniform: [0.1, 0.3]}}
    trials: 2
    success: {time_limit_s: 60}
)");
  const SuiteSpec s = read_suite_file(suite);
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.seed, 7u);
  ASSERT_EQ(s.scenarios.size(), 2u);
  EXPECT_EQ(s.scenarios[0].grid_points, 2u);
  EXPECT_EQ(s.scenarios[0].trial_count(), 6u);
  EXPECT_EQ(s.scenarios[0].terrain_name, "step");
  EXPECT_EQ(s.scenarios[1].trial_count(), 2u);
  ASSERT_EQ(s.gate.rules.size(), 1u);
  EXPECT_EQ(*s.gate.rules[0].min_success_rate, 0.8);

  const auto refs = expand_trials(s, {});
  ASSERT_EQ(refs.size(), 8u);
  EXPECT_EQ(refs[0].id, "step_a#0");
  EXPECT_EQ(refs[7].id, "rubble#1");

  const Trial t = make_trial(s, refs[1]);
  EXPECT_EQ(t.seed, core::trial_seed(7, "step_a", 1));
  EXPECT_EQ(t.grid_point, 1u);
  EXPECT_EQ(t.resolved["terrain"]["height_m"].as<double>(), 0.3);
  EXPECT_EQ(t.resolved["controller"]["name"].as<std::string>(), "kanazawa2025");
  const double mass = t.resolved["robot"]["mass_kg"].as<double>();
  EXPECT_GE(mass, 45.0);
  EXPECT_LT(mass, 50.0);
  EXPECT_EQ(t.resolved_yaml.find("uniform"), std::string::npos) << t.resolved_yaml;
  EXPECT_EQ(*t.success.goal.x_min_m, 2.0);
  EXPECT_EQ(t.success.time_limit_s, 30.0);
  EXPECT_NEAR(std::fabs(t.start.yaw_rad), std::fabs(t.start.yaw_rad), 0);
  EXPECT_LE(std::fabs(t.start.yaw_rad), core::deg_to_rad(5));
  // The scenario's partial success block merges over the suite's.
  const Trial r = make_trial(s, refs[6]);
  EXPECT_EQ(r.success.time_limit_s, 60.0);
  EXPECT_EQ(*r.success.goal.x_min_m, 2.0);
  // Same inputs, same trial.
  EXPECT_EQ(make_trial(s, refs[1]).resolved_yaml, t.resolved_yaml);
  EXPECT_EQ(make_trial(s, refs[1]).scenario_hash, t.scenario_hash);
}

TEST_F(SuiteFiles, ABlockOfAnotherTypeReplacesTheSuitesInsteadOfMerging) {
  write("suites/defaults.yaml", kDefaults);
  const fs::path suite = write("suites/main.yaml", R"(name: demo
include: defaults.yaml
command: {type: constant, v_mps: 0.2}
scenarios:
  - {name: same_type, terrain: {type: flat}, trials: 1, command: {omega_radps: 0.1}}
  - name: other_type
    terrain: {type: flat}
    trials: 1
    command: {type: pure_pursuit, waypoints_m: [[5, 0]]}
)");
  const SuiteSpec s = read_suite_file(suite);
  const std::vector<TrialRef> refs = expand_trials(s, {});
  const YAML::Node same = make_trial(s, refs[0]).resolved["command"];
  EXPECT_EQ(same["v_mps"].as<double>(), 0.2) << "same type: keys merge";
  EXPECT_EQ(same["omega_radps"].as<double>(), 0.1);
  const YAML::Node other = make_trial(s, refs[1]).resolved["command"];
  EXPECT_EQ(other["type"].as<std::string>(), "pure_pursuit");
  EXPECT_FALSE(other["v_mps"]) << "another type: the suite's keys do not leak in";
}

TEST_F(SuiteFiles, ARobotNamedInAnIncludeFromAnotherFolderIsTheOneBesideThatInclude) {
  fs::create_directories(dir_ / "common");
  fs::create_directories(dir_ / "study");
  write("common/robot.yaml", "kind: robot\n");
  write("common/defaults.yaml",
        std::string(kDefaults).replace(std::string(kDefaults).find("robot: {mass_kg: 47}"),
                                       std::string("robot: {mass_kg: 47}").size(),
                                       "robot: robot.yaml"));
  const fs::path suite = write("study/main.yaml", R"(name: demo
include: ../common/defaults.yaml
scenarios:
  - {name: a, terrain: {type: flat}, trials: 1}
)");
  const SuiteSpec s = read_suite_file(suite);
  const YAML::Node robot = make_trial(s, expand_trials(s, {})[0]).resolved["robot"];
  EXPECT_EQ(fs::path(robot.as<std::string>()),
            fs::weakly_canonical(dir_ / "common" / "robot.yaml"));
  // Written in the suite's own folder, a relative robot path stays as written (the runner
  // resolves it from there, ancestors included), so suites keep their hashes.
  write("study/defaults.yaml",
        std::string(kDefaults).replace(std::string(kDefaults).find("robot: {mass_kg: 47}"),
                                       std::string("robot: {mass_kg: 47}").size(),
                                       "robot: assets/crawler/robot.yaml"));
  const fs::path local = write("study/local.yaml", R"(name: demo
include: defaults.yaml
scenarios:
  - {name: a, terrain: {type: flat}, trials: 1}
)");
  const SuiteSpec l = read_suite_file(local);
  EXPECT_EQ(make_trial(l, expand_trials(l, {})[0]).resolved["robot"].as<std::string>(),
            "assets/crawler/robot.yaml");
}

TEST_F(SuiteFiles, TerrainFilesResolveInTheFolderOfTheFileThatNamesThem) {
  // A relative `file:` means the same from any working directory: in the suite's folder for an
  // inline terrain (plain or drawn), in the terrain file's folder for a named one.
  write("suites/defaults.yaml", kDefaults);
  write("terrains/hill.yaml", "type: heightmap\nfile: data/hill.csv\ncell_m: 0.05\n");
  const fs::path suite = write("suites/main.yaml", R"(name: demo
include: defaults.yaml
scenarios:
  - {name: inline, terrain: {type: heightmap, file: dem.csv, cell_m: 0.05}, trials: 1}
  - name: drawn
    terrain: {type: mesh, file: {choice: [a.stl, /abs/b.stl]}}
    trials: 4
  - {name: named, terrain: hill, trials: 1}
)");
  const fs::path elsewhere = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  const SuiteSpec s = read_suite_file(suite);
  fs::current_path(elsewhere);
  const auto file_of = [&s](const std::string& id) {
    return make_trial(s, expand_trials(s, {"", {}, id, 0, 1}).at(0))
        .resolved["terrain"]["file"]
        .as<std::string>();
  };
  EXPECT_EQ(file_of("inline#0"), (dir_ / "suites" / "dem.csv").string());
  EXPECT_EQ(file_of("named#0"), (dir_ / "terrains" / "data" / "hill.csv").string());
  std::set<std::string> drawn;
  for (int i = 0; i < 4; ++i) drawn.insert(file_of("drawn#" + std::to_string(i)));
  for (const std::string& f : drawn) {
    EXPECT_TRUE(f == (dir_ / "suites" / "a.stl").string() || f == "/abs/b.stl") << f;
  }
}

TEST_F(SuiteFiles, SelectionFilterTrialsAndShards) {
  write("suites/defaults.yaml", kDefaults);
  const fs::path suite = write("suites/main.yaml", R"(name: demo
include: defaults.yaml
scenarios:
  - {name: step_a, terrain: {type: flat}, trials: 5}
  - {name: stairs, terrain: {type: flat}, trials: 4}
)");
  const SuiteSpec s = read_suite_file(suite);
  EXPECT_EQ(expand_trials(s, {"step_*", {}, "", 0, 1}).size(), 5u);
  EXPECT_EQ(expand_trials(s, {"stairs#3", {}, "", 0, 1}).size(), 1u);
  EXPECT_EQ(expand_trials(s, {"", 2, "", 0, 1}).size(), 4u);
  EXPECT_EQ(expand_trials(s, {"", {}, "stairs#2", 0, 1}).at(0).id, "stairs#2");
  EXPECT_THROW(expand_trials(s, {"", {}, "nope#1", 0, 1}), core::InputError);
  // fnmatch patterns, several separated by commas.
  EXPECT_EQ(expand_trials(s, {"st?p_[ab]", {}, "", 0, 1}).size(), 5u);
  EXPECT_EQ(expand_trials(s, {"step_a#1,stairs", {}, "", 0, 1}).size(), 5u);
  EXPECT_EQ(expand_trials(s, {"stairs#[01], stairs#3", {}, "", 0, 1}).size(), 3u);
  // A filter that matches nothing is bad input naming what there is, not an empty run.
  try {
    expand_trials(s, {"stair", {}, "", 0, 1});
    ADD_FAILURE() << "a filter matching nothing ran nothing silently";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--filter 'stair' matches no scenario or trial"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("step_a, stairs"), std::string::npos) << e.what();
  }
  std::set<std::string> ids;
  size_t total = 0;
  for (size_t i = 0; i < 3; ++i) {
    for (const auto& r : expand_trials(s, {"", {}, "", i, 3})) {
      ids.insert(r.id);
      ++total;
    }
  }
  EXPECT_EQ(total, 9u);
  EXPECT_EQ(ids.size(), 9u);
  EXPECT_EQ(parse_shard("1/4"), (std::pair<size_t, size_t>{1, 4}));
  EXPECT_THROW(parse_shard("4/4"), core::InputError);
  EXPECT_THROW(parse_shard("x"), core::InputError);
}

TEST_F(SuiteFiles, RefusesASuiteWithoutSuccessCriteria) {
  const fs::path suite = write("suites/bad.yaml", R"(kind: suite
name: bad
scenarios:
  - {name: a, terrain: {type: flat}, trials: 2}
)");
  const std::string e = error_of(suite);
  EXPECT_NE(e.find("no success criteria"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.yaml:4:"), std::string::npos) << e;
}

TEST_F(SuiteFiles, RefusesZeroTrialsAndReportsEveryProblemWithItsPlace) {
  write("suites/defaults.yaml", kDefaults);
  const fs::path suite = write("suites/bad.yaml", R"(kind: suite
name: bad
include: defaults.yaml
scenarios:
  - name: a
    terrain: {type: flat, h: {uniform: [1, 0]}}
    trials: 0
  - name: b
    terain: {type: flat}
    trials: 1
    success: {time_limit_s: -1}
)");
  const std::string e = error_of(suite);
  EXPECT_NE(e.find("bad.yaml:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("zero trials"), std::string::npos) << e;
  EXPECT_NE(e.find("scenarios[0].terrain.h.uniform"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'terain' (did you mean 'terrain'?)"), std::string::npos) << e;
  EXPECT_NE(e.find("scenarios[1].success.time_limit_s"), std::string::npos) << e;
}

TEST_F(SuiteFiles, RefusesUnknownTerrainNamesAndIncludeCycles) {
  write("suites/defaults.yaml", kDefaults);
  const fs::path a = write("suites/a.yaml", "include: [b.yaml]\nname: a\n");
  write("suites/b.yaml", "include: [a.yaml]\n");
  EXPECT_NE(error_of(a).find("include cycle"), std::string::npos);
  const fs::path c = write("suites/c.yaml", R"(name: c
include: defaults.yaml
scenarios: [{name: x, terrain: nowhere, trials: 1}]
)");
  EXPECT_NE(error_of(c).find("no terrain named 'nowhere'"), std::string::npos) << error_of(c);
}

TEST_F(SuiteFiles, ExpandedSuiteIsStableAndHashed) {
  write("suites/defaults.yaml", kDefaults);
  const fs::path suite = write("suites/main.yaml", R"(name: demo
include: defaults.yaml
scenarios: [{name: s, terrain: {type: flat}, trials: 1}]
)");
  const SuiteSpec s1 = read_suite_file(suite);
  const SuiteSpec s2 = read_suite_file(suite);
  EXPECT_EQ(s1.expanded_yaml, s2.expanded_yaml);
  EXPECT_EQ(s1.hash, s2.hash);
  EXPECT_EQ(s1.hash.size(), 16u);
  EXPECT_NE(s1.expanded_yaml.find("trial_document"), std::string::npos);
}

TEST_F(SuiteFiles, SuiteTextResolvesIncludesAndTerrainsFromItsBaseDirectory) {
  write("suites/defaults.yaml", kDefaults);
  write("terrains/flat.yaml", "type: flat\n");
  const SuiteSpec s = read_suite_string(
      "name: inline\ninclude: defaults.yaml\nscenarios: [{name: f, terrain: flat, trials: 2}]\n",
      "inline.yaml", dir_ / "suites");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.scenarios.at(0).document["terrain"]["type"].as<std::string>(), "flat");
}

TEST_F(SuiteFiles, ABillionTrialsAreCountedAndStreamedAndARunOfThemIsRefusedWithAnEstimate) {
  write("suites/defaults.yaml", kDefaults);
  const SuiteSpec s = read_suite_string(
      "name: huge\ninclude: defaults.yaml\nscenarios:\n"
      "  - {name: flat, terrain: {type: flat}, trials: 1000000000}\n"
      "  - {name: grid, terrain: {type: flat, yaw_deg: {grid: [0, 10, 20]}}, trials: 2}\n",
      "huge.yaml", dir_ / "suites");
  EXPECT_EQ(count_trials(s, {}), 1000000006u);
  EXPECT_EQ(count_trials(s, {"grid", {}, "", 0, 1}), 6u);
  EXPECT_EQ(count_trials(s, {"", {}, "", 3, 1000}), 1000001u);  // trials 3, 1003, ...
  EXPECT_EQ(count_trials(s, {"", {}, "", 7, 1000}), 1000000u);
  EXPECT_EQ(count_trials(s, {"", 1, "", 0, 1}), 4u);
  // Listing streams: the first trials arrive without the other 10^9 being made first.
  std::vector<std::string> first;
  struct Enough {};
  try {
    for_each_trial(s, {}, [&](const TrialRef& ref) {
      first.push_back(ref.id);
      if (first.size() == 3) throw Enough{};
    });
  } catch (const Enough&) {
  }
  EXPECT_EQ(first, (std::vector<std::string>{"flat#0", "flat#1", "flat#2"}));
  try {
    expand_trials(s, {});
    ADD_FAILURE() << "a billion trials were expanded for a run";
  } catch (const core::InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("holds 1000000006 trials (flat 1000000000, grid 6)"), std::string::npos)
        << message;
    EXPECT_NE(message.find("at most 1000000"), std::string::npos) << message;
    // kDefaults' time limit times the trials, at 5x real time per core: decades of compute.
    EXPECT_NE(message.find(" years on this machine's"), std::string::npos) << message;
  }
  // Narrowed, the same suite runs.
  EXPECT_EQ(expand_trials(s, {"", 1, "", 0, 1}).size(), 4u);
  // Counts saturate instead of wrapping: 10^12 repetitions of a 10^8-point grid.
  std::string axes;
  for (int i = 0; i < 8; ++i) {
    axes += "      p" + std::to_string(i) + ": {grid: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}\n";
  }
  const SuiteSpec wide = read_suite_string(
      "name: wide\ninclude: defaults.yaml\nscenarios:\n  - name: w\n    trials: 1000000000000\n"
      "    terrain:\n      type: flat\n" +
          axes,
      "wide.yaml", dir_ / "suites");
  EXPECT_EQ(wide.scenarios.at(0).grid_points, 100000000u);
  EXPECT_EQ(count_trials(wide, {}), std::numeric_limits<uint64_t>::max());
  EXPECT_THROW(expand_trials(wide, {}), core::InputError);
}

}  // namespace
}  // namespace crawlbench::batch
