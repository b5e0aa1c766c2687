// Fuzz target `external_reply`: the reply lines of an external controller's child process.
#include <string>
#include <string_view>

#include "control/api_adapter.hpp"
#include "control/external_controller.hpp"
#include "fuzz/fuzz_targets.hpp"

namespace crawlbench::fuzz {

// Input: lines as a child would print them. Each line is read as the reply to `hello`, to
// `reset` and to a tick, and a tick's reply is checked as the controller's output is.
void external_reply_body(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  size_t begin = 0;
  while (begin <= input.size()) {
    size_t end = input.find('\n', begin);
    if (end == std::string_view::npos) end = input.size();
    const std::string line(input.substr(begin, end - begin));
    begin = end + 1;
    try {
      (void)control::parse_hello_reply(line);
    } catch (const control::ExternalReplyError& e) {
      note_refusal(e);
    }
    try {
      control::parse_ready_reply(line);
    } catch (const control::ExternalReplyError& e) {
      note_refusal(e);
    }
    api::TickOutput out{};
    std::string mode;
    try {
      control::parse_tick_reply(line, "tick at t = 0.000 s", out, mode);
      control::check_output(out, "it");
    } catch (const control::ControllerError& e) {  // ExternalReplyError or check_output's
      note_refusal(e);
    }
  }
}

}  // namespace crawlbench::fuzz
