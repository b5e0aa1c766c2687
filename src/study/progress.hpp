#pragma once
/// Progress of a batch on stderr: a bar redrawn in place on a terminal (done/total, successes,
/// trials/s, ETA), plain lines every few seconds otherwise, nothing with -q. Thread-safe.

#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

namespace crawlbench::study {

class Progress {
 public:
  enum class Style { kBar, kLines, kQuiet };
  /// `already_done` trials (from a resumed run) count towards done but not towards the rate.
  Progress(std::ostream& out, Style style, size_t total, size_t already_done = 0,
           size_t already_successes = 0, double line_period_s = 10.0);
  /// One trial finished.
  void finished(bool success);
  /// The last line (ends the bar with a newline).
  void close();
  /// The text of the current state: "37/120 done, 30 ok, 2.4 trials/s, ETA 35 s".
  std::string status() const;

 private:
  void draw(bool force);
  std::ostream& out_;
  Style style_;
  size_t total_, done_, successes_, done_here_ = 0;
  double line_period_s_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  mutable std::mutex mutex_;
};

}  // namespace crawlbench::study
