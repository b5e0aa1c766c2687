// Fuzz target `external_reply`: the reply lines of an external controller's child process.
#include <string>
#include <string_view>

#include "fuzz/fuzz_targets.hpp"
#include "hosting/api_adapter.hpp"
#include "hosting/external_controller.hpp"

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
      (void)hosting::parse_hello_reply(line);
    } catch (const hosting::ExternalReplyError& e) {
      note_refusal(e);
    }
    try {
      hosting::parse_ready_reply(line);
    } catch (const hosting::ExternalReplyError& e) {
      note_refusal(e);
    }
    api::TickOutput out{};
    std::string mode;
    try {
      hosting::parse_tick_reply(line, "tick at t = 0.000 s", out, mode);
      hosting::check_output(out, "it");
    } catch (const hosting::ControllerError& e) {  // ExternalReplyError or check_output's
      note_refusal(e);
    }
  }
}

}  // namespace crawlbench::fuzz
