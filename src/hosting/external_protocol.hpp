#pragma once
/// The external controller protocol (version 1, src/hosting/README.md) on text, apart from any
/// process so that it can be tested and fuzzed: reading the child's reply lines, writing the
/// tick request and the numbers the requests carry.

#include <string>

#include "crawlbench/controller.hpp"
#include "hosting/api_adapter.hpp"

namespace crawlbench::hosting {

/// The protocol version the `hello` message carries; a child answering another is refused.
inline constexpr int kExternalProtocolVersion = 1;

/// A reply line of the child that breaks the protocol. The message says what was wrong;
/// ExternalController adds the child's command, kills the child and rethrows it.
class ExternalReplyError : public ControllerError {
 public:
  using ControllerError::ControllerError;
};

/// What the child said in its `hello` reply.
struct HelloReply {
  std::string name = "external";
  bool wants_cloud = false;  ///< asked for "cloud" in `inputs`
  bool wants_map = false;    ///< asked for "elevation_map" in `inputs`
};

// The readers of the child's reply lines, apart from the process so that they can be tested
// and fuzzed on text. Each throws ExternalReplyError on a line that breaks the protocol.

/// The reply to `hello`: {"type": "hello", "protocol": 1, "name": ..., "inputs": [...]}.
HelloReply parse_hello_reply(const std::string& line);
/// The reply to `reset`: {"type": "ready"} (or {"error": "..."}).
void parse_ready_reply(const std::string& line);
/// The reply to a tick (`at` names it in messages: "tick at t = 1.000 s"): targets_rad, and
/// optionally belt_speed_mps and mode, written to `out`; `mode` holds the mode label that
/// out.mode then points into.
void parse_tick_reply(const std::string& line, const std::string& at, api::TickOutput& out,
                      std::string& mode);

/// The `tick` request line (with its newline) into `out`, which it overwrites (a buffer reused
/// tick after tick): time, attitude, rates, joints, the command, the kinematics; the cloud when
/// `with_cloud` (null before the first scan); the grid when `with_map` (`map`, null while there
/// is none).
void write_tick_request(std::string& out, const api::TickInput& in, bool with_cloud, bool with_map,
                        const api::ElevationMap* map);

/// Appends a double as the shortest text that reads back to the same value (JSON null for
/// non-finite values, which JSON cannot hold): a controller computing in doubles then sees
/// exactly the built-in's inputs.
void append_number(std::string& out, double value);
/// Appends `n` doubles as a JSON list of append_number texts.
void append_array(std::string& out, const double* values, int n);

}  // namespace crawlbench::hosting
