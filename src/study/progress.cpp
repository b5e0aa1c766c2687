#include "study/progress.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace crawlbench::study {
namespace {

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  std::ostringstream out;
  const long total = std::lround(s);
  if (total >= 3600) {
    out << total / 3600 << "h" << std::setw(2) << std::setfill('0') << (total % 3600) / 60 << "m";
  } else if (total >= 60) {
    out << total / 60 << "m" << std::setw(2) << std::setfill('0') << total % 60 << "s";
  } else {
    out << total << "s";
  }
  return out.str();
}

}  // namespace

Progress::Progress(std::ostream& out, Style style, size_t total, size_t already_done,
                   size_t already_successes, double line_period_s)
    : out_(out),
      style_(style),
      total_(total),
      done_(already_done),
      successes_(already_successes),
      line_period_s_(line_period_s),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

std::string Progress::status() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done_here_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : NAN;
  std::ostringstream s;
  s << done_ << "/" << total_ << " done, " << successes_ << " ok, " << std::fixed
    << std::setprecision(rate < 10 ? 2 : 1) << rate << " trials/s, ETA "
    << (done_ >= total_ ? "0s" : duration_text(eta));
  return s.str();
}

void Progress::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (style_ == Style::kBar) {
    if (!force && since < 0.2) return;
    constexpr int kWidth = 30;
    const int filled =
        total_ ? static_cast<int>(kWidth * static_cast<double>(done_) / total_) : kWidth;
    out_ << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] "
         << status() << "\033[K" << std::flush;
  } else if (style_ == Style::kLines) {
    if (!force && since < line_period_s_) return;
    out_ << "progress: " << status() << "\n" << std::flush;
  }
  last_draw_ = now;
}

void Progress::finished(bool success) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  ++done_here_;
  if (success) ++successes_;
  draw(done_ == total_);
}

void Progress::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (style_ == Style::kQuiet) return;
  if (style_ == Style::kBar) {
    draw(true);
    out_ << "\n" << std::flush;
  } else {
    draw(true);
  }
}

}  // namespace crawlbench::study
