// Runs the crawlbench binary as a user would and checks its output and exit codes.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/command_run.hpp"

namespace crawlbench {
namespace {

using testing::CommandRun;
using testing::run_command;

CommandRun run(const std::string& arguments) { return testing::run_crawlbench(arguments); }

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

class CliTest : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("crawlbench_cli_test_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return (dir_ / name).string();
  }
};

TEST_F(CliTest, HelpExplainsCommandsAndExitCodes) {
  const CommandRun r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"version", "list", "validate", "Exit codes", "2 bad usage"}) {
    EXPECT_TRUE(contains(r.output, word)) << word << " missing from:\n" << r.output;
  }
}

TEST_F(CliTest, EverySubcommandHasHelpThatNamesItsOptions) {
  EXPECT_TRUE(contains(run("list --help").output, "--json"));
  const CommandRun validate = run("validate --help");
  EXPECT_EQ(validate.exit_code, 0);
  EXPECT_TRUE(contains(validate.output, "--kind"));
  EXPECT_TRUE(contains(validate.output, "FILE"));
  EXPECT_EQ(run("version --help").exit_code, 0);
}

TEST_F(CliTest, BadUsageExitsTwo) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("no-such-command").exit_code, 2);
  EXPECT_EQ(run("validate").exit_code, 2);
  EXPECT_EQ(run("list --no-such-flag").exit_code, 2);
}

TEST_F(CliTest, VersionPrintsPrecision) {
  const CommandRun r = run("version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "crawlbench "));
  EXPECT_TRUE(contains(r.output, "bullet precision: double"));
}

TEST_F(CliTest, ListShowsConfigKinds) {
  const CommandRun r = run("list");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "controller"));
  EXPECT_EQ(run("list --json").output.front(), '[');
}

TEST_F(CliTest, ShippedConfigsAreValid) {
  const CommandRun r = run("validate " + std::string(CRAWLBENCH_SOURCE_DIR) +
                           "/configs/controllers/kanazawa2025.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, ": ok"));
}

// The Foundation acceptance case: one file with a misspelt key, a string where a number
// belongs, a negative length and a syntax error; every problem is reported with its location.
TEST_F(CliTest, ValidateReportsEveryProblemWithLocationAndKeyPath) {
  const std::string file = write("bad.yaml",
                                 "kind: controller\n"
                                 "type: kanazawa2025\n"
                                 "kinematics:\n"
                                 "  body_lenght_m: 0.45\n"
                                 "  flipper_length_m: abc\n"
                                 "  pulley_radius_m: -0.08\n"
                                 "grid_map:\n"
                                 "  resolution_m: [0.04\n"
                                 "pose_control:\n"
                                 "  alpha_pitch: 0.1\n");
  const CommandRun r = run("validate " + file);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, file + ":4:3: error: kinematics.body_lenght_m: unknown key "
                                        "'body_lenght_m' (did you mean 'body_length_m'?)"))
      << r.output;
  EXPECT_TRUE(contains(r.output, file + ":5:21: error: kinematics.flipper_length_m: expected a "
                                        "number > 0, found 'abc'"))
      << r.output;
  EXPECT_TRUE(contains(r.output, file + ":6:20: error: kinematics.pulley_radius_m: expected a "
                                        "number > 0, found -0.08"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "YAML syntax error")) << r.output;
  EXPECT_TRUE(contains(r.output, "the problem starts on line 8")) << r.output;
  EXPECT_TRUE(contains(r.output, "4 problems")) << r.output;
}

TEST_F(CliTest, ValidateUnknownKindSuggests) {
  const CommandRun r = run("validate " + write("k.yaml", "kind: controler\n"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "did you mean 'controller'")) << r.output;
}

TEST_F(CliTest, ValidateWithoutKindAsksForIt) {
  const CommandRun r = run("validate " + write("k.yaml", "a: 1\n"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "--kind")) << r.output;
}

TEST_F(CliTest, ValidateEmptyBinaryAndMissingFiles) {
  const std::string empty = write("empty.yaml", "");
  const std::string binary = write("binary.yaml", std::string("\x89PNG\r\n\x1a\n\0\0\0", 11));
  const std::string missing = (dir_ / "missing.yaml").string();
  const CommandRun r = run("validate " + empty + " " + binary + " " + missing);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, empty + ": error: the file is empty")) << r.output;
  EXPECT_TRUE(contains(r.output, binary + ": error: not a YAML text file")) << r.output;
  EXPECT_TRUE(contains(r.output, missing + ": error: cannot read the file: it does not exist"))
      << r.output;
  EXPECT_FALSE(contains(r.output, "internal error")) << r.output;
}

// A suite whose grid holds a value out of range at its third point, and a scenario whose
// heightmap file exists but is garbage: validate finds both (it once read only each
// scenario's first trial and never opened the terrain's file).
TEST_F(CliTest, ValidateChecksEveryGridPointAndReadsTerrainFiles) {
  write("garbage.csv", "1, 2, x\n\x01\x02\n");
  const std::string suite =
      write("grid.yaml",
            "kind: suite\nname: g\nrobot: " + std::string(CRAWLBENCH_SOURCE_DIR) +
                "/assets/crawler/robot.yaml\n"
                "success: {goal: {x_min_m: 1}, time_limit_s: 1}\n"
                "controller: fixed\ncommand: {type: constant, v_mps: 0.2}\n"
                "scenarios:\n"
                "  - name: yaw\n    terrain: {type: step, height_m: 0.1, yaw_deg: {grid: [-30, "
                "-60, -80]}}\n"
                "    trials: 1\n"
                "  - name: dem\n"
                "    terrain: {type: heightmap, file: garbage.csv, cell_m: 0.05}\n    trials: 1\n");
  const std::string elsewhere = std::filesystem::temp_directory_path().string();
  const CommandRun r =
      run_command("cd " + elsewhere + " && " + CRAWLBENCH_BINARY + " validate " + suite);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "yaw#2")) << r.output;
  EXPECT_TRUE(contains(r.output, "-80")) << r.output;
  EXPECT_FALSE(contains(r.output, "yaw#0")) << r.output;
  EXPECT_TRUE(contains(r.output, "dem#0: terrain:")) << r.output;
  EXPECT_TRUE(contains(r.output, (dir_ / "garbage.csv").string())) << r.output;
}

// A problem in a trial's block is reported where the user wrote the key, in the suite or in
// the include it came from, not at a line of the expanded trial document; a drawn or swept
// value says so.
TEST_F(CliTest, ErrorsNameTheUsersFileAndLine) {
  write("base.yaml", "kind: suite\nphysics: {dt_s: 0.001, solver_iteratons: 50}\n");
  const std::string suite = write(
      "loc.yaml",
      "kind: suite\nname: loc\ninclude: base.yaml\nrobot: " + std::string(CRAWLBENCH_SOURCE_DIR) +
          "/assets/crawler/robot.yaml\n"
          "success: {goal: {x_min_m: 1}, time_limit_s: 1}\n"
          "controller: fixed\ncommand: {type: constant, v_mps: 0.2}\n"
          "scenarios:\n"
          "  - name: yaw\n"
          "    terrain: {type: step, height_m: 0.1, yaw_deg: {grid: [-30, -80]}}\n"
          "    trials: 1\n");
  const CommandRun r = run("validate " + suite);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, (dir_ / "loc.yaml").string() + ":10:")) << r.output;
  EXPECT_TRUE(contains(r.output, "terrain.yaw_deg")) << r.output;
  EXPECT_TRUE(contains(r.output, "in trial yaw#1; the value drawn or swept")) << r.output;
  EXPECT_TRUE(contains(r.output, (dir_ / "base.yaml").string() + ":2:")) << r.output;
  EXPECT_TRUE(contains(r.output, "physics.solver_iteratons")) << r.output;
  EXPECT_FALSE(contains(r.output, "trial yaw#1:")) << r.output;  // no expanded-document line
}

TEST_F(CliTest, AFilterThatMatchesNothingIsBadInput) {
  const std::string suite =
      write("f.yaml", "kind: suite\nname: f\nrobot: " + std::string(CRAWLBENCH_SOURCE_DIR) +
                          "/assets/crawler/robot.yaml\n"
                          "success: {goal: {x_min_m: 1}, time_limit_s: 1}\n"
                          "controller: fixed\ncommand: {type: constant, v_mps: 0.2}\n"
                          "scenarios:\n  - {name: flat_a, terrain: {type: flat}, trials: 1}\n"
                          "  - {name: flat_b, terrain: {type: flat}, trials: 1}\n");
  const CommandRun r = run("run " + suite + " --filter 'step*' --list");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "matches no scenario or trial")) << r.output;
  EXPECT_TRUE(contains(r.output, "flat_a, flat_b")) << r.output;
  const CommandRun two = run("run " + suite + " --filter 'flat_?#0,nothing' --list");
  EXPECT_EQ(two.exit_code, 0) << two.output;
  EXPECT_TRUE(contains(two.output, "flat_a#0")) << two.output;
  EXPECT_TRUE(contains(two.output, "flat_b#0")) << two.output;
}

TEST_F(CliTest, ValidateDirectoryIsAnError) {
  const CommandRun r = run("validate " + dir_.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.output, "directory")) << r.output;
}

// A suite named by a bare file name from its own folder (`cd suites && crawlbench run s.yaml`):
// its folder is the empty path, and the terrain lookup must still walk up from the working
// directory instead of failing to make "" absolute.
TEST_F(CliTest, SuiteGivenAsBareFileNameFindsItsNamedTerrain) {
  std::filesystem::create_directories(dir_ / "terrains");
  write("terrains/little_step.yaml", "kind: terrain\ntype: step\nheight_m: 0.1\ndistance_m: 1.0\n");
  write("bare.yaml",
        "kind: suite\nname: bare\nsuccess: {goal: {x_min_m: 2.0}, time_limit_s: 5}\n"
        "scenarios:\n  - {name: s, terrain: little_step, trials: 2}\n");
  const CommandRun r = testing::run_command(
      "cd " + dir_.string() + " && " + std::string(CRAWLBENCH_BINARY) + " run bare.yaml --list");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "s#1")) << r.output;
}

}  // namespace
}  // namespace crawlbench

namespace crawlbench {
namespace {

// `validate` on a suite starts its external controller and greets it (hello, reset with the
// trial's params) as a run would: a controller that cannot start, refuses its params or is
// not a controller at all is bad input before anything runs, not an error in every trial.
class ValidateController : public CliTest {
 protected:
  std::string suite_with(const std::string& controller) {
    return write("s.yaml", "kind: suite\nname: v\nrobot: " + std::string(CRAWLBENCH_SOURCE_DIR) +
                               "/assets/crawler/robot.yaml\ncontroller: " + controller +
                               "\nsuccess: {goal: {x_min_m: 2.0}, time_limit_s: 5}\n"
                               "scenarios:\n  - {name: flat, terrain: {type: flat}, trials: 1}\n");
  }
  std::string example() const {
    return std::string(CRAWLBENCH_SOURCE_DIR) + "/tests/examples/external/leveling_controller.py";
  }
};

TEST_F(ValidateController, AWorkingExternalControllerIsValid) {
  const CommandRun r = run(
      "validate " + suite_with("{command: [python3, " + example() + "], params: {gain_per_s: 2}}"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(ValidateController, AParameterTheControllerRefusesIsBadInput) {
  const CommandRun r = run(
      "validate " + suite_with("{command: [python3, " + example() + "], params: {gian_per_s: 2}}"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "gian_per_s")) << r.output;
}

TEST_F(ValidateController, AProgramThatIsNoControllerIsBadInput) {
  const CommandRun r = run("validate " + suite_with("{command: [python3, -c, 'print(42)']}"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "trial flat#0: controller")) << r.output;
}

TEST_F(ValidateController, AMissingPluginIsBadInput) {
  const CommandRun r = run("validate " + suite_with("{plugin: no_such_libmine.so}"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "no_such_libmine.so")) << r.output;
}

}  // namespace
}  // namespace crawlbench
