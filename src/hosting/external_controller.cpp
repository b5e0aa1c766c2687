#include "hosting/external_controller.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "hosting/child_process.hpp"

namespace crawlbench::hosting {

using Clock = ChildProcess::Clock;

/// A worker's child between trials: its process, which command and folder it runs (the pool's
/// key), and what it said in its `hello`.
struct ExternalProcess {
  ExternalProcess(const ExternalSpec& spec, std::string pool_key)
      : child(spec.command, spec.working_directory), key(std::move(pool_key)) {}
  ChildProcess child;
  std::string key;
  HelloReply hello;
};

namespace {

std::string seconds_text(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", s);
  return buffer;
}

std::string pool_key(const ExternalSpec& spec) {
  std::string key = spec.working_directory.string();
  for (const std::string& word : spec.command) key += '\0' + word;
  return key;
}

}  // namespace

ExternalSpec read_external_spec(const core::ConfigNode& node) {
  ExternalSpec spec;
  node.allow("kind");
  node.allow("type");
  node.read("command", spec.command);
  if (node.has("command") && spec.command.empty()) {
    node.error_at("command", "must name a program (a non-empty list: [program, args...])");
  }
  spec.params = read_controller_params(node.child("params"));
  spec.elevation_map = read_elevation_map_params(node.child("elevation_map"));
  node.read("tick_timeout_s", spec.tick_timeout_s, core::Range::left_open(0.0, 600.0));
  node.read("startup_timeout_s", spec.startup_timeout_s, core::Range::left_open(0.0, 600.0));
  return spec;
}

ExternalChildPool::ExternalChildPool() = default;
ExternalChildPool::~ExternalChildPool() = default;

ExternalController::ExternalController(ExternalSpec spec, ExternalChildPool& children)
    : spec_(std::move(spec)), children_(children) {
  if (spec_.command.empty()) throw ControllerError("external controller: empty command");
  const std::string key = pool_key(spec_);
  auto& pool = children_.idle_;
  for (auto it = pool.begin(); it != pool.end(); ++it) {
    if ((*it)->key == key) {
      std::unique_ptr<ExternalProcess> idle = std::move(*it);
      pool.erase(it);
      // A child that ended while idle is not this trial's failure: start a new one.
      if (idle->child.alive()) process_ = std::move(idle);
      break;
    }
  }
  if (!process_) {
    process_ = std::make_unique<ExternalProcess>(spec_, key);
    const std::string hello =
        "{\"type\":\"hello\",\"protocol\":" + std::to_string(kExternalProtocolVersion) +
        ",\"api_version\":" + std::to_string(api::kControllerApiVersion) + "}\n";
    const std::string line = request(hello, spec_.startup_timeout_s, "hello");
    try {
      process_->hello = parse_hello_reply(line);
    } catch (const ExternalReplyError& e) {
      fail(e.what());
    }
  }
  name_ = process_->hello.name;
  wants_cloud_ = process_->hello.wants_cloud;
  if (process_->hello.wants_map) map_builder_.emplace(spec_.elevation_map);
}

ExternalController::~ExternalController() {
  if (process_) children_.idle_.push_back(std::move(process_));
}

int ExternalController::pid() const { return process_ ? process_->child.pid() : -1; }

void ExternalController::fail(const std::string& reason) {
  process_->child.kill_now();
  process_.reset();
  throw ControllerError("external controller " + command_text(spec_.command) + " " + reason);
}

std::string ExternalController::request(const std::string& line, double timeout_s,
                                        const std::string& what) {
  if (!process_) {
    throw ControllerError("external controller " + command_text(spec_.command) +
                          " failed earlier in this trial");
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  const std::string limit = "within " + seconds_text(timeout_s) + " s (" +
                            (what == "hello" ? "startup_timeout_s" : "tick_timeout_s") + ")";
  bool timed_out = false;
  if (!process_->child.write_all(line, deadline, timed_out)) {
    if (timed_out) fail("did not read its " + what + " request " + limit + "; killed it");
    fail(process_->child.exit_description() + " before its " + what + " request");
  }
  std::string reply;
  switch (process_->child.read_line(reply, deadline)) {
    case ChildProcess::Read::kLine:
      return reply;
    case ChildProcess::Read::kTimeout:
      fail("did not reply to " + what + " " + limit + "; killed it");
    case ChildProcess::Read::kEndOfFile:
      break;
  }
  fail(process_->child.exit_description() + " without replying to " + what);
}

void ExternalController::reset() {
  const std::string what = "reset";
  message_ = "{\"type\":\"reset\",\"params\":" + spec_.params.json + "}\n";
  const std::string line = request(message_, spec_.tick_timeout_s, what);
  try {
    parse_ready_reply(line);
  } catch (const ExternalReplyError& e) {
    fail(e.what());
  }
}

void ExternalController::tick(const api::TickInput& in, api::TickOutput& out) {
  const std::string at = "tick at t = " + seconds_text(in.time_s) + " s";
  const api::ElevationMap* map = map_builder_ ? map_builder_->build(in) : nullptr;
  write_tick_request(message_, in, wants_cloud_, map_builder_.has_value(), map);
  const std::string line = request(message_, spec_.tick_timeout_s, at);

  try {
    parse_tick_reply(line, at, out, mode_);
  } catch (const ExternalReplyError& e) {
    fail(e.what());
  }
  try {
    check_output(out, "it");
  } catch (const ControllerError& e) {
    fail(std::string("at ") + at + ": " + e.what());
  }
}

}  // namespace crawlbench::hosting
