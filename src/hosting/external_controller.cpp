#include "hosting/external_controller.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <thread>

extern char** environ;

namespace crawlbench::hosting {

using Clock = std::chrono::steady_clock;

namespace {

std::string command_text(const std::vector<std::string>& command) {
  std::string text;
  for (const std::string& word : command) text += (text.empty() ? "" : " ") + word;
  return "`" + text + "`";
}

/// The first 80 characters of a line, for messages.
std::string excerpt(const std::string& line) {
  std::string out = line.size() > 80 ? line.substr(0, 80) + "..." : line;
  for (char& c : out) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return "'" + out + "'";
}

std::string seconds_text(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", s);
  return buffer;
}

/// Appends a double as the shortest text that reads back to the same value (JSON null for
/// non-finite values, which JSON cannot hold).
void append_number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

void append_array(std::string& out, const double* values, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += ',';
    append_number(out, values[i]);
  }
  out += ']';
}

}  // namespace

/// A child process whose stdin and stdout are one end of a socket pair (a socket, not a pipe,
/// so that writing to a dead child gives EPIPE with MSG_NOSIGNAL instead of killing us with
/// SIGPIPE). Our end is non-blocking and close-on-exec, so children started by other threads
/// never inherit it and each child sees end-of-file when we close ours.
class ExternalProcess {
 public:
  ExternalProcess(const ExternalSpec& spec, std::string key) : key_(std::move(key)) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
      throw ControllerError(std::string("socketpair() failed: ") + std::strerror(errno));
    }
    fd_ = fds[0];
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    if (!spec.working_directory.empty()) {
      posix_spawn_file_actions_addchdir_np(&actions, spec.working_directory.c_str());
    }
    std::vector<char*> argv;
    for (const std::string& word : spec.command) argv.push_back(const_cast<char*>(word.c_str()));
    argv.push_back(nullptr);
    // The environment plus PYTHONUNBUFFERED=1: a Python child that forgets flush=True still
    // answers line by line.
    std::vector<std::string> env_strings;
    for (char** e = environ; *e != nullptr; ++e) {
      if (std::strncmp(*e, "PYTHONUNBUFFERED=", 17) != 0) env_strings.emplace_back(*e);
    }
    env_strings.emplace_back("PYTHONUNBUFFERED=1");
    std::vector<char*> envp;
    for (std::string& s : env_strings) envp.push_back(s.data());
    envp.push_back(nullptr);
    // posix_spawnp (not fork + exec): safe in a multi-threaded process, and it reports a
    // program that cannot be executed as an error here.
    const int rc = ::posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) {
      ::close(fd_);
      fd_ = -1;
      pid_ = -1;
      throw ControllerError("external controller " + command_text(spec.command) +
                            ": cannot start it: " + std::strerror(rc));
    }
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  }

  ~ExternalProcess() {
    if (fd_ >= 0) ::close(fd_);  // the child reads end-of-file and should exit
    if (pid_ > 0) {
      const auto deadline = Clock::now() + std::chrono::milliseconds(500);
      while (::waitpid(pid_, nullptr, WNOHANG) == 0) {
        if (Clock::now() > deadline) {
          ::kill(pid_, SIGKILL);
          ::waitpid(pid_, nullptr, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  }

  const std::string& key() const { return key_; }

  /// False when the child has closed its end (it exited while idle between trials).
  bool alive() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return true;
    char byte = 0;
    return ::recv(fd_, &byte, 1, MSG_PEEK | MSG_DONTWAIT) != 0;
  }
  int pid() const { return pid_; }

  /// Kills the child at once (it hung or misbehaved) and reaps it.
  void kill_now() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

  /// Writes all of `data` before the deadline. Returns false when the child is gone (EPIPE)
  /// or the deadline passed (`timed_out` says which).
  bool write_all(const std::string& data, Clock::time_point deadline, bool& timed_out) {
    timed_out = false;
    size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
      if (n > 0) {
        done += static_cast<size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        if (!wait_for(POLLOUT, deadline)) {
          timed_out = true;
          return false;
        }
        continue;
      }
      return false;
    }
    return true;
  }

  enum class Read { kLine, kEndOfFile, kTimeout };
  /// The next line (without its newline) before the deadline.
  Read read_line(std::string& line, Clock::time_point deadline) {
    for (;;) {
      const size_t newline = buffer_.find('\n', scanned_);
      if (newline != std::string::npos) {
        line.assign(buffer_, 0, newline);
        buffer_.erase(0, newline + 1);
        scanned_ = 0;
        return Read::kLine;
      }
      scanned_ = buffer_.size();
      char chunk[65536];
      const ssize_t n = ::read(fd_, chunk, sizeof(chunk));
      if (n > 0) {
        buffer_.append(chunk, static_cast<size_t>(n));
        continue;
      }
      if (n == 0) return Read::kEndOfFile;
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        if (!wait_for(POLLIN, deadline)) return Read::kTimeout;
        continue;
      }
      return Read::kEndOfFile;  // ECONNRESET and the like: the child is gone
    }
  }

  /// After end-of-file: how the child ended ("exited with status 3", "was killed by signal
  /// 9"), waiting up to 1 s for it; "closed its stdout" if it is still running.
  std::string exit_description() {
    if (pid_ <= 0) return "has ended";
    int status = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(1);
    pid_t r = 0;
    while ((r = ::waitpid(pid_, &status, WNOHANG)) == 0 && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (r != pid_) return "closed its stdout";
    pid_ = -1;
    if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) {
      const int sig = WTERMSIG(status);
      return "was killed by signal " + std::to_string(sig) + " (" + ::strsignal(sig) + ")";
    }
    return "ended";
  }

  std::string name = "external";
  bool wants_cloud = false;
  bool wants_map = false;

 private:
  bool wait_for(short events, Clock::time_point deadline) {
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() < 0) return false;
      pollfd p{fd_, events, 0};
      const int r = ::poll(&p, 1, static_cast<int>(left.count()) + 1);
      if (r > 0) return true;  // ready, or an error/hang-up the next call reports
      if (r < 0 && errno != EINTR) return false;
      if (r == 0 && Clock::now() >= deadline) return false;
    }
  }

  std::string key_;
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string buffer_;
  size_t scanned_ = 0;  // buffer_ holds no newline before this
};

namespace {

/// This worker thread's idle children, by command and folder: one per worker, reused across
/// its trials. Destroyed (children told to exit) when the thread ends.
std::vector<std::unique_ptr<ExternalProcess>>& idle_processes() {
  thread_local std::vector<std::unique_ptr<ExternalProcess>> pool;
  return pool;
}

std::string pool_key(const ExternalSpec& spec) {
  std::string key = spec.working_directory.string();
  for (const std::string& word : spec.command) key += '\0' + word;
  return key;
}

/// The reply's "type" when it is a string; "" when absent or of another kind (json::value()
/// would throw a type_error for a non-string "type", which is a wrong reply, not a crash).
std::string reply_type(const nlohmann::json& reply) {
  const auto type = reply.find("type");
  return type != reply.end() && type->is_string() ? type->get<std::string>() : std::string();
}

}  // namespace

HelloReply parse_hello_reply(const std::string& line) {
  const nlohmann::json reply = nlohmann::json::parse(line, nullptr, false);
  if (!reply.is_object() || reply_type(reply) != "hello") {
    throw ExternalReplyError("answered hello with " + excerpt(line) +
                             ", not {\"type\": \"hello\", \"protocol\": 1, ...}");
  }
  const auto protocol = reply.find("protocol");
  // Compared as a 64-bit integer: get<int>() would wrap 4294967297 to protocol 1.
  if (protocol == reply.end() || !protocol->is_number_integer() ||
      protocol->get<int64_t>() != kExternalProtocolVersion) {
    throw ExternalReplyError(
        "speaks protocol " + (protocol == reply.end() ? std::string("(none)") : protocol->dump()) +
        "; this crawlbench speaks protocol " + std::to_string(kExternalProtocolVersion));
  }
  HelloReply hello;
  if (auto n = reply.find("name"); n != reply.end() && n->is_string()) {
    hello.name = n->get<std::string>();
  }
  if (auto inputs = reply.find("inputs"); inputs != reply.end()) {
    if (!inputs->is_array()) throw ExternalReplyError("hello: 'inputs' must be a list of names");
    for (const auto& input : *inputs) {
      if (input == "cloud") {
        hello.wants_cloud = true;
      } else if (input == "elevation_map") {
        hello.wants_map = true;
      } else {
        throw ExternalReplyError("hello: unknown input " + input.dump() +
                                 " (known: \"cloud\", \"elevation_map\")");
      }
    }
  }
  return hello;
}

void parse_ready_reply(const std::string& line) {
  const nlohmann::json reply = nlohmann::json::parse(line, nullptr, false);
  if (reply.is_discarded()) {
    throw ExternalReplyError("replied to reset with invalid JSON: " + excerpt(line));
  }
  if (reply.is_object() && reply.contains("error") && reply["error"].is_string()) {
    throw ExternalReplyError("refused the reset: " + reply["error"].get<std::string>());
  }
  if (!reply.is_object() || reply_type(reply) != "ready") {
    throw ExternalReplyError("replied to reset with " + excerpt(line) +
                             ", not {\"type\": \"ready\"}");
  }
}

void parse_tick_reply(const std::string& line, const std::string& at, api::TickOutput& out,
                      std::string& mode) {
  nlohmann::json reply;
  try {
    reply = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double's range ("1e999").
    throw ExternalReplyError("replied to " + at + " with invalid JSON " + excerpt(line) + " (" +
                             e.what() + ")");
  }
  if (!reply.is_object()) {
    throw ExternalReplyError("replied to " + at + " with " + excerpt(line) + ", not an object");
  }
  if (auto e = reply.find("error"); e != reply.end()) {
    throw ExternalReplyError("reported an error at " + at + ": " +
                             (e->is_string() ? e->get<std::string>() : e->dump()));
  }
  const auto targets = reply.find("targets_rad");
  if (targets == reply.end() || !targets->is_array() || targets->size() != 4) {
    throw ExternalReplyError("replied to " + at + " with " + excerpt(line) +
                             ": no \"targets_rad\" list of 4 numbers (LF, LB, RF, RB)");
  }
  for (int f = 0; f < 4; ++f) {
    const auto& value = (*targets)[f];
    if (!value.is_number()) {
      throw ExternalReplyError("replied to " + at + ": targets_rad[" + std::to_string(f) + "] is " +
                               value.dump() + ", not a number");
    }
    out.joint_targets_rad[f] = value.get<double>();
  }
  if (auto belt = reply.find("belt_speed_mps"); belt != reply.end() && !belt->is_null()) {
    if (!belt->is_number()) {
      throw ExternalReplyError("replied to " + at + ": belt_speed_mps is not a number or null");
    }
    out.has_belt_speed = true;
    out.belt_speed_mps = belt->get<double>();
  }
  if (auto m = reply.find("mode"); m != reply.end() && !m->is_null()) {
    if (!m->is_string())
      throw ExternalReplyError("replied to " + at + ": mode is not a string or null");
    mode = m->get<std::string>();
    out.mode = mode.c_str();
  }
}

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

ExternalController::ExternalController(ExternalSpec spec) : spec_(std::move(spec)) {
  if (spec_.command.empty()) throw ControllerError("external controller: empty command");
  const std::string key = pool_key(spec_);
  auto& pool = idle_processes();
  for (auto it = pool.begin(); it != pool.end(); ++it) {
    if ((*it)->key() == key) {
      std::unique_ptr<ExternalProcess> idle = std::move(*it);
      pool.erase(it);
      // A child that ended while idle is not this trial's failure: start a new one.
      if (idle->alive()) process_ = std::move(idle);
      break;
    }
  }
  if (!process_) {
    process_ = std::make_unique<ExternalProcess>(spec_, key);
    const std::string hello =
        "{\"type\":\"hello\",\"protocol\":" + std::to_string(kExternalProtocolVersion) +
        ",\"api_version\":" + std::to_string(api::kControllerApiVersion) + "}\n";
    const std::string line = request(hello, spec_.startup_timeout_s, "hello");
    HelloReply hello_reply;
    try {
      hello_reply = parse_hello_reply(line);
    } catch (const ExternalReplyError& e) {
      fail(e.what());
    }
    process_->name = hello_reply.name;
    process_->wants_cloud = hello_reply.wants_cloud;
    process_->wants_map = hello_reply.wants_map;
  }
  name_ = process_->name;
  wants_cloud_ = process_->wants_cloud;
  if (process_->wants_map) map_builder_.emplace(spec_.elevation_map);
}

ExternalController::~ExternalController() {
  if (process_) idle_processes().push_back(std::move(process_));
}

int ExternalController::pid() const { return process_ ? process_->pid() : -1; }

void ExternalController::fail(const std::string& reason) {
  process_->kill_now();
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
  if (!process_->write_all(line, deadline, timed_out)) {
    if (timed_out) fail("did not read its " + what + " request " + limit + "; killed it");
    fail(process_->exit_description() + " before its " + what + " request");
  }
  std::string reply;
  switch (process_->read_line(reply, deadline)) {
    case ExternalProcess::Read::kLine:
      return reply;
    case ExternalProcess::Read::kTimeout:
      fail("did not reply to " + what + " " + limit + "; killed it");
    case ExternalProcess::Read::kEndOfFile:
      break;
  }
  fail(process_->exit_description() + " without replying to " + what);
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
  std::string& m = message_;
  m.clear();
  m += "{\"type\":\"tick\",\"time_s\":";
  append_number(m, in.time_s);
  m += ",\"roll_rad\":";
  append_number(m, in.roll_rad);
  m += ",\"pitch_rad\":";
  append_number(m, in.pitch_rad);
  m += ",\"angular_velocity_R\":";
  append_array(m, in.angular_velocity_R, 3);
  m += ",\"joint_angles_rad\":";
  append_array(m, in.joint_angles_rad, 4);
  m += ",\"joint_velocities_radps\":";
  append_array(m, in.joint_velocities_radps, 4);
  m += ",\"command\":{\"v_mps\":";
  append_number(m, in.command_v_mps);
  m += ",\"omega_radps\":";
  append_number(m, in.command_omega_radps);
  const api::Kinematics& k = *in.kinematics;
  m += "},\"kinematics\":{\"body_length_m\":";
  append_number(m, k.body_length_m);
  m += ",\"body_width_m\":";
  append_number(m, k.body_width_m);
  m += ",\"flipper_length_m\":";
  append_number(m, k.flipper_length_m);
  m += ",\"flipper_width_m\":";
  append_number(m, k.flipper_width_m);
  m += ",\"pulley_radius_m\":";
  append_number(m, k.pulley_radius_m);
  m += ",\"joint_centre_R\":";
  append_array(m, k.joint_centre_R, 3);
  m += '}';
  if (wants_cloud_) {
    m += ",\"cloud\":";
    if (in.cloud_xyz_R == nullptr) {
      m += "null";
    } else {
      m += "{\"stamp_s\":";
      append_number(m, in.cloud_stamp_s);
      m += ",\"points_R\":[";
      for (size_t i = 0; i < in.cloud_size; ++i) {
        if (i > 0) m += ',';
        append_array(m, in.cloud_xyz_R + 3 * i, 3);
      }
      m += "]}";
    }
  }
  if (map_builder_) {
    m += ",\"elevation_map\":";
    const api::ElevationMap* map = map_builder_->build(in);
    if (map == nullptr) {
      m += "null";
    } else {
      m += "{\"cells_x\":" + std::to_string(map->cells_x) +
           ",\"cells_y\":" + std::to_string(map->cells_y) + ",\"resolution_m\":";
      append_number(m, map->resolution_m);
      m += ",\"x0_m\":";
      append_number(m, map->x0_m);
      m += ",\"y0_m\":";
      append_number(m, map->y0_m);
      m += ",\"heights_m\":[";  // one list per x row, null where no point fell
      for (size_t i = 0; i < map->cells_x; ++i) {
        if (i > 0) m += ',';
        append_array(m, map->heights_m + i * map->cells_y, static_cast<int>(map->cells_y));
      }
      m += "]}";
    }
  }
  m += "}\n";
  const std::string line = request(m, spec_.tick_timeout_s, at);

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
