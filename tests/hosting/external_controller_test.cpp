// The external-process controller on hand-made inputs: the example Python controller, the
// protocol's failure modes (a child that exits, hangs past the limit, prints garbage or the
// wrong shape), reuse of a worker's child (its pool) and restart after a failure.

#include "hosting/external_controller.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <nlohmann/json.hpp>

#include "control/baselines.hpp"

namespace crawlbench::hosting {

using control::ImuLevelingController;
using control::ImuLevelingParams;
using control::Kinematics;
namespace {

const std::string kSource = CRAWLBENCH_SOURCE_DIR;
const std::string kExample = kSource + "/tests/examples/external/leveling_controller.py";
const std::string kMisbehaving = kSource + "/tests/hosting/external/misbehaving.py";
// Debian's interpreter: a pyenv shim on PATH may take a second to start (DESIGN.md).
const std::string kPython = "/usr/bin/python3";

ExternalSpec spec_of(std::vector<std::string> command, double tick_timeout_s = 1.0) {
  ExternalSpec spec;
  spec.command = std::move(command);
  spec.tick_timeout_s = tick_timeout_s;
  return spec;
}

/// A tilted robot: pitch nose up, left side up, so the leveling rule moves every flipper.
api::TickInput input_at(double t, const api::Kinematics& k) {
  api::TickInput in{};
  in.time_s = t;
  in.roll_rad = 0.1 * std::sin(t);
  in.pitch_rad = -0.2 + 0.05 * t;
  in.command_v_mps = 0.2;
  in.kinematics = &k;
  return in;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ControllerError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ExternalController, ExampleMatchesTheBuiltinImuLevelingBitForBit) {
  ExternalChildPool children;  // this test's worker
  const api::Kinematics k = to_api(Kinematics{});
  ExternalController external(spec_of({kPython, kExample}), children);
  EXPECT_EQ(std::string(external.name()), "leveling_controller.py");
  BuiltinController builtin(std::make_unique<ImuLevelingController>(ImuLevelingParams{}));
  for (int trial = 0; trial < 2; ++trial) {  // reset() starts the second trial afresh
    external.reset();
    builtin.reset();
    for (int i = 0; i < 40; ++i) {
      const api::TickInput in = input_at(0.05 * i, k);
      api::TickOutput a{}, b{};
      external.tick(in, a);
      builtin.tick(in, b);
      for (int f = 0; f < 4; ++f) EXPECT_EQ(a.joint_targets_rad[f], b.joint_targets_rad[f]);
      EXPECT_EQ(a.mode, nullptr);
    }
  }
}

TEST(ExternalController, ParamsReachTheChildAndBadOnesEndTheTrialWithItsMessage) {
  ExternalChildPool children;  // this test's worker
  const api::Kinematics k = to_api(Kinematics{});
  ExternalSpec spec = spec_of({kPython, kExample});
  spec.params.json = R"({"label_modes": true, "gain_per_s": 3.0})";
  ExternalController labelled(spec, children);
  labelled.reset();
  api::TickOutput out{};
  labelled.tick(input_at(0.0, k), out);
  ASSERT_NE(out.mode, nullptr);
  EXPECT_STREQ(out.mode, "leveling");

  spec.params.json = R"({"gian_per_s": 3.0})";
  ExternalController misspelt(spec, children);
  const std::string message = error_of([&] { misspelt.reset(); });
  EXPECT_NE(message.find("unknown parameter(s): gian_per_s"), std::string::npos) << message;
}

TEST(ExternalController, AWorkersIdleChildIsReusedByItsNextTrialAndEndsWithItsPool) {
  int first_pid = -1;
  {
    ExternalChildPool children;  // one worker's
    {
      ExternalController a(spec_of({kPython, kExample}), children);
      first_pid = a.pid();
      EXPECT_GT(first_pid, 0);
      EXPECT_EQ(children.idle(), 0u);
    }
    EXPECT_EQ(children.idle(), 1u) << "a healthy child goes back to its worker's pool";
    ExternalController b(spec_of({kPython, kExample}), children);
    EXPECT_EQ(b.pid(), first_pid);
    // A second controller while the first is in use gets its own child.
    ExternalController c(spec_of({kPython, kExample}), children);
    EXPECT_NE(c.pid(), first_pid);
    // Another worker's pool never hands out this worker's child.
    ExternalChildPool other;
    ExternalController d(spec_of({kPython, kExample}), other);
    EXPECT_NE(d.pid(), first_pid);
    EXPECT_NE(d.pid(), c.pid());
  }
  // The controllers gave their children back, and the pools ended them (reaped: no such
  // process, not even a zombie).
  EXPECT_EQ(::kill(first_pid, 0), -1);
  EXPECT_EQ(errno, ESRCH);
}

TEST(ExternalController, AChildThatEndedWhileIdleIsReplacedWithoutFailingTheNextTrial) {
  ExternalChildPool children;  // this test's worker
  // A controller that exits right after replying to its first tick.
  const std::string script =
      "import json, sys\n"
      "for line in sys.stdin:\n"
      "    m = json.loads(line)\n"
      "    if m['type'] == 'hello': print(json.dumps({'type': 'hello', 'protocol': 1}), "
      "flush=True)\n"
      "    elif m['type'] == 'reset': print(json.dumps({'type': 'ready'}), flush=True)\n"
      "    else:\n"
      "        print(json.dumps({'targets_rad': [0, 0, 0, 0]}), flush=True)\n"
      "        sys.exit(0)\n";
  const api::Kinematics k = to_api(Kinematics{});
  const ExternalSpec spec = spec_of({kPython, "-c", script});
  int pid = -1;
  {
    ExternalController first(spec, children);
    pid = first.pid();
    first.reset();
    api::TickOutput out{};
    first.tick(input_at(0.0, k), out);
  }
  ::usleep(200000);  // let it exit
  ExternalController second(spec, children);
  EXPECT_NE(second.pid(), pid);
  second.reset();
  api::TickOutput out{};
  second.tick(input_at(0.0, k), out);
}

TEST(ExternalController, AChildThatAsksForTheElevationMapGetsTheGrid) {
  ExternalChildPool children;  // this test's worker
  // Replies with what it received: grid size, the centre cell's height, the count of no-data
  // cells, and whether a cloud came along (it must not: it asked for the map only).
  const std::string script =
      "import json, sys\n"
      "for line in sys.stdin:\n"
      "    m = json.loads(line)\n"
      "    if m['type'] == 'hello': print(json.dumps({'type': 'hello', 'protocol': 1, "
      "'inputs': ['elevation_map']}), flush=True)\n"
      "    elif m['type'] == 'reset': print(json.dumps({'type': 'ready'}), flush=True)\n"
      "    else:\n"
      "        g = m['elevation_map']\n"
      "        h = g['heights_m']\n"
      "        nulls = sum(v is None for row in h for v in row)\n"
      "        print(json.dumps({'targets_rad': [len(h), len(h[0]), h[len(h) // 2][len(h[0]) // "
      "2], "
      "nulls + 1000 * ('cloud' in m)]}), flush=True)\n";
  const api::Kinematics k = to_api(Kinematics{});
  ExternalSpec spec = spec_of({kPython, "-c", script});
  spec.elevation_map.half_length_x_m = 0.2;
  spec.elevation_map.half_width_y_m = 0.1;
  spec.elevation_map.resolution_m = 0.1;  // 5 x 3 cells
  ExternalController controller(spec, children);
  controller.reset();
  const std::vector<double> xyz = {0.0, 0.0, 0.25, 0.0, 0.0, -0.5, 0.19, 0.09, 1.0};
  api::TickInput in = input_at(0.0, k);
  in.roll_rad = in.pitch_rad = 0.0;
  in.cloud_xyz_R = xyz.data();
  in.cloud_size = 3;
  api::TickOutput out{};
  controller.tick(in, out);
  EXPECT_EQ(out.joint_targets_rad[0], 5);
  EXPECT_EQ(out.joint_targets_rad[1], 3);
  EXPECT_EQ(out.joint_targets_rad[2], 0.25);  // the higher of the two points in the centre
  EXPECT_EQ(out.joint_targets_rad[3], 13);    // 15 cells, 2 with points, no cloud sent
}

struct Misbehaviour {
  const char* how;
  const char* reason;  ///< expected in the error message
};

class ExternalFailure : public ::testing::TestWithParam<Misbehaviour> {};

TEST_P(ExternalFailure, EndsTheTrialWithAClearReasonAndTheNextTrialStartsAFreshChild) {
  ExternalChildPool children;  // this test's worker
  const api::Kinematics k = to_api(Kinematics{});
  const ExternalSpec spec = spec_of({kPython, kMisbehaving, GetParam().how, "0.5"}, 0.3);
  int pid = -1;
  const auto start = std::chrono::steady_clock::now();
  {
    ExternalController controller(spec, children);
    pid = controller.pid();
    controller.reset();
    api::TickOutput out{};
    controller.tick(input_at(0.0, k), out);  // before 0.5 s it behaves
    EXPECT_STREQ(out.mode, "fine");
    const std::string message = error_of([&] { controller.tick(input_at(0.6, k), out); });
    EXPECT_NE(message.find(GetParam().reason), std::string::npos) << message;
    EXPECT_NE(message.find("tick at t = 0.600 s"), std::string::npos) << message;
    EXPECT_NE(message.find("misbehaving.py"), std::string::npos) << message;
    // Later calls in the failed trial fail at once.
    EXPECT_NE(error_of([&] { controller.tick(input_at(0.65, k), out); }).find("failed earlier"),
              std::string::npos);
  }
  // The hang was cut at the limit (0.3 s), not at the child's 30 s sleep.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  ExternalController next(spec, children);
  EXPECT_NE(next.pid(), pid);
  next.reset();
  api::TickOutput out{};
  next.tick(input_at(0.0, k), out);
  EXPECT_STREQ(out.mode, "fine");
}

INSTANTIATE_TEST_SUITE_P(
    Protocol, ExternalFailure,
    ::testing::Values(Misbehaviour{"exit", "exited with status 3 without replying"},
                      Misbehaviour{"sleep",
                                   "did not reply to tick at t = 0.600 s within 0.300 s "
                                   "(tick_timeout_s); killed it"},
                      Misbehaviour{"garbage", "with invalid JSON 'this is not json'"},
                      Misbehaviour{"shape", "no \"targets_rad\" list of 4 numbers"}),
    [](const auto& test) { return std::string(test.param.how); });

TEST(ExternalController, AProgramThatCannotStartOrSpeaksAnotherProtocolIsRefused) {
  ExternalChildPool children;  // this test's worker
  EXPECT_NE(error_of([&] {
              ExternalController c(spec_of({"/nonexistent/controller"}), children);
            }).find("cannot start it"),
            std::string::npos);
  const std::string message = error_of([&] {
    ExternalController c(spec_of({kPython, "-c",
                                  "import sys; sys.stdin.readline(); "
                                  "print('{\"type\": \"hello\", \"protocol\": 7}', flush=True)"}),
                         children);
  });
  EXPECT_NE(message.find("speaks protocol 7; this crawlbench speaks protocol 1"), std::string::npos)
      << message;
}

// The tick request on text alone: every number reads back to the same double, and the cloud and
// the grid appear only for a child that asked for them (null while there is none).
TEST(ExternalRequests, ATickRequestCarriesTheInputsExactlyAndOnlyWhatWasAskedFor) {
  const api::Kinematics k = to_api(Kinematics{});
  api::TickInput in = input_at(1.0 / 3.0, k);
  in.joint_angles_rad[2] = -0.1;
  std::string line = "left over from the previous tick";
  write_tick_request(line, in, false, false, nullptr);
  ASSERT_EQ(line.back(), '\n');
  ASSERT_EQ(line.find('\n'), line.size() - 1) << "one line";
  nlohmann::json request = nlohmann::json::parse(line);
  EXPECT_EQ(request["type"], "tick");
  EXPECT_EQ(request["time_s"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(request["roll_rad"].get<double>(), in.roll_rad);
  EXPECT_EQ(request["joint_angles_rad"][2].get<double>(), -0.1);
  EXPECT_EQ(request["command"]["v_mps"].get<double>(), 0.2);
  EXPECT_EQ(request["kinematics"]["flipper_length_m"].get<double>(), k.flipper_length_m);
  EXPECT_FALSE(request.contains("cloud"));
  EXPECT_FALSE(request.contains("elevation_map"));

  write_tick_request(line, in, true, true, nullptr);
  request = nlohmann::json::parse(line);
  EXPECT_TRUE(request["cloud"].is_null());
  EXPECT_TRUE(request["elevation_map"].is_null());

  const double points[] = {1.0, 2.0, 3.0, 0.1, -0.2, 0.3};
  in.cloud_xyz_R = points;
  in.cloud_size = 2;
  in.cloud_stamp_s = 0.25;
  const double heights[] = {0.0, 0.05, std::nan(""), 0.1, 0.2, 0.3};
  const api::ElevationMap map{2, 3, 0.05, -0.05, -0.05, heights};
  write_tick_request(line, in, true, true, &map);
  request = nlohmann::json::parse(line);
  EXPECT_EQ(request["cloud"]["stamp_s"].get<double>(), 0.25);
  EXPECT_EQ(request["cloud"]["points_R"][1][1].get<double>(), -0.2);
  EXPECT_EQ(request["elevation_map"]["cells_x"], 2);
  EXPECT_EQ(request["elevation_map"]["heights_m"][0][1].get<double>(), 0.05);
  EXPECT_TRUE(request["elevation_map"]["heights_m"][0][2].is_null()) << "no point: null";
  EXPECT_EQ(request["elevation_map"]["heights_m"][1][2].get<double>(), 0.3);
}

// The reply readers on text alone (they are also the `external_reply` fuzz target's body).
TEST(ExternalReplies, AreReadWithoutAChild) {
  const HelloReply hello =
      parse_hello_reply(R"({"type":"hello","protocol":1,"name":"mine","inputs":["cloud"]})");
  EXPECT_EQ(hello.name, "mine");
  EXPECT_TRUE(hello.wants_cloud);
  EXPECT_FALSE(hello.wants_map);
  EXPECT_THROW(parse_hello_reply(R"({"type":"hello","protocol":2})"), ExternalReplyError);
  EXPECT_NO_THROW(parse_ready_reply(R"({"type":"ready"})"));
  EXPECT_THROW(parse_ready_reply(R"({"error":"no"})"), ExternalReplyError);
  // A "type" that is not a string is a wrong reply, not a JSON type error escaping the reader
  // (an external_reply fuzz finding, kept in tests/fuzz/regressions/external_reply/); a
  // protocol number that only wraps to 1 as an int is not protocol 1.
  for (const char* reply : {R"({"type":1})", R"({"type":["hello"],"protocol":1})",
                            R"({"type":"hello","protocol":4294967297})"}) {
    EXPECT_THROW(parse_hello_reply(reply), ExternalReplyError) << reply;
  }
  EXPECT_THROW(parse_ready_reply(R"({"type":1})"), ExternalReplyError);
  EXPECT_THROW(parse_ready_reply(R"({"type":null})"), ExternalReplyError);
  api::TickOutput out{};
  std::string mode;
  parse_tick_reply(R"({"targets_rad":[0.1,-0.2,0.3,-0.4],"belt_speed_mps":0.2,"mode":"climb"})",
                   "tick", out, mode);
  EXPECT_DOUBLE_EQ(out.joint_targets_rad[3], -0.4);
  EXPECT_TRUE(out.has_belt_speed);
  EXPECT_EQ(std::string(out.mode), "climb");
  EXPECT_THROW(parse_tick_reply(R"({"targets_rad":[0,0,0]})", "tick", out, mode),
               ExternalReplyError);
}

}  // namespace
}  // namespace crawlbench::hosting
