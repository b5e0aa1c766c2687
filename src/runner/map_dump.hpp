#pragma once
/// `crawlbench run --dump-maps T1,T2,...`: what the controller saw and decided at chosen
/// moments of each trial, for debugging a failure (as the paper's Fig. 5 shows its layers).
///
/// At the first control tick at or after each time, a built-in map controller's tick is
/// written to <output>/maps/<trial file name>/t<time>/:
///   map.csv           every layer of the map in B, one row per cell (perception/layer_export)
///   map_<layer>.png   each layer seen from above (+x up, +y left; grey = no data)
///   tick.json         the pose, IMU, joints, command, mode, targets, the pose target, the
///                     reference points, each flipper's Algorithm 1 result and the contacts
/// Plugins and external controllers get tick.json without their internals.

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "runner/simulation_runner.hpp"

namespace crawlbench::runner {

/// Parses "0.5,2,7.25" (simulated seconds, each finite and >= 0). Throws core::InputError
/// naming the bad item.
std::vector<double> parse_dump_times(const std::string& text);

class MapDumper {
 public:
  MapDumper(std::filesystem::path output_dir, std::vector<double> times_s);
  /// The TickObserver: thread-safe; several trials may tick at once.
  void on_tick(const TickView& view);
  /// Dumps written so far.
  size_t written() const;
  std::filesystem::path directory() const { return output_dir_ / "maps"; }

 private:
  void write(const TickView& view, double requested_s) const;

  std::filesystem::path output_dir_;
  std::vector<double> times_s_;  // sorted
  mutable std::mutex mutex_;
  std::map<std::string, size_t> next_;  // trial id -> index of the next time to dump
  size_t written_ = 0;
};

/// A TickObserver that forwards to `dumper` (kept alive by the observer).
TickObserver map_dump_observer(std::shared_ptr<MapDumper> dumper);

}  // namespace crawlbench::runner
