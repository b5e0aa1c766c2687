#pragma once
/// External-process controllers: `controller: {command: ["python3", "mine.py"], ...}` runs a
/// child process that speaks JSON lines on its stdin/stdout (protocol: src/hosting/README.md,
/// "External controller protocol"). A worker's children wait between its trials in its
/// ExternalChildPool, which the scheduler owns (batch::WorkerResources): a worker's next trial
/// with the same command reuses the child (a `reset` message starts each trial), and a child
/// that failed is replaced.

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "crawlbench/controller.hpp"
#include "hosting/api_adapter.hpp"
#include "hosting/external_protocol.hpp"

namespace crawlbench::hosting {

/// `controller: {command: [...], params: {...}, tick_timeout_s, startup_timeout_s}`.
struct ExternalSpec {
  std::vector<std::string> command;  ///< program and arguments (searched on PATH), non-empty
  ControllerParams params;           ///< sent with every `reset`
  ElevationMapParams elevation_map;  ///< `elevation_map:`, for a child that asks for the grid
  double tick_timeout_s = 1.0;       ///< longest wait for one reply (tick or reset), s, in (0, 600]
  double startup_timeout_s = 10.0;   ///< longest wait for the `hello` reply, s, in (0, 600]
  /// The child's working directory (the runner sets the suite's folder); empty = ours.
  std::filesystem::path working_directory;
};
/// Reads `command`, `params`, `tick_timeout_s`, `startup_timeout_s` (and accepts `kind`).
ExternalSpec read_external_spec(const core::ConfigNode& node);

struct ExternalProcess;

/// A worker's idle children, by command and working directory. Only one trial at a time uses
/// a worker's pool. Destroying it tells its children to exit (end of file on their stdin) and
/// kills those still running 0.5 s later.
class ExternalChildPool {
 public:
  ExternalChildPool();
  ~ExternalChildPool();
  ExternalChildPool(const ExternalChildPool&) = delete;
  ExternalChildPool& operator=(const ExternalChildPool&) = delete;

  /// Children waiting for a trial.
  size_t idle() const { return idle_.size(); }

 private:
  friend class ExternalController;
  std::vector<std::unique_ptr<ExternalProcess>> idle_;
};

/// One trial's controller on a worker's child process. The constructor takes an idle child of
/// the same command from `children` (or starts one and exchanges `hello`); the destructor
/// gives a healthy child back to `children`, which must outlive it. reset() sends `reset`, tick()
/// one `tick` request and waits for its reply. Any failure — the child exits, does not answer
/// within the limit, prints invalid JSON or a reply of the wrong shape — kills the child and throws
/// ControllerError with the reason; the next trial starts a new child.
class ExternalController final : public api::Controller {
 public:
  ExternalController(ExternalSpec spec, ExternalChildPool& children);
  ~ExternalController() override;

  const char* name() const override { return name_.c_str(); }
  void reset() override;
  void tick(const api::TickInput& input, api::TickOutput& output) override;

  /// The child's process id (for tests), or -1.
  int pid() const;

 private:
  [[noreturn]] void fail(const std::string& reason);
  std::string request(const std::string& line, double timeout_s, const std::string& what);

  ExternalSpec spec_;
  ExternalChildPool& children_;
  std::unique_ptr<ExternalProcess> process_;
  std::string name_ = "external";
  bool wants_cloud_ = false;
  std::optional<ElevationMapBuilder> map_builder_;  // when the child asks for the grid
  std::string mode_;     // the last reply's mode label (TickOutput::mode points into it)
  std::string message_;  // reused request buffer
};

}  // namespace crawlbench::hosting
