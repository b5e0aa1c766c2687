#pragma once
/// The controller's compute per trial (issue 22): what each control tick cost in CPU and wall
/// time, and a calibration workload timed on the same worker so that tick times compare across
/// machines. Reference: src/batch/README.md, "Controller compute".
///
/// Tick times and calibrations vary between runs of the same binary, like wall time: they live
/// in the record's `compute` block, outside `metrics`, and determinism checks ignore them
/// (records.hpp, without_wall_time).

#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

namespace crawlbench::batch {

/// The calibration workload's cost on the reference machine (the 2-core AMD EPYC the
/// project's figures were measured on), µs per repetition: normalised tick times are in
/// "µs on the reference machine", tick × reference / calibration. Only ratios of normalised
/// times enter the gate's tests, so this constant cancels there; it makes the numbers read as
/// times. Measured with `crawlbench bench batch_compute_bench` (BM_CalibrationRepetition)
/// on that machine: 417-431 µs with another job on its second core.
inline constexpr double kReferenceCalibrationUs = 400.0;

/// The calibration: the fixed workload's CPU and wall time per repetition on one worker
/// thread (medians over the repetitions of one measurement), µs.
struct Calibration {
  double cpu_us = 0.0;
  double wall_us = 0.0;
};

/// Times the calibration workload now, on the calling thread: `repetitions` runs of a fixed
/// kernel (a 2.5D max-height grid of a fixed 6,000-point cloud of a step, dilated, then line
/// searches over it: the kind of work a map-based flipper controller does per tick). The
/// kernel is frozen here on purpose, separate from perception/ and control/, so that
/// optimising a built-in controller does not move the yardstick its plugins are measured by.
/// About 0.4 ms per repetition on the reference machine.
Calibration measure_calibration(int repetitions = 25);

/// A trial's calibration, sampled on its worker thread over the trial: a few repetitions at
/// the start, then one every few ticks, so that it sees the machine as the ticks did (a
/// neighbour that starts mid-run, a clock that ramps up). The result is the median of all.
class CalibrationSampler {
 public:
  explicit CalibrationSampler(int at_start = 5, int every_ticks = 8);
  ~CalibrationSampler();
  CalibrationSampler(const CalibrationSampler&) = delete;
  CalibrationSampler& operator=(const CalibrationSampler&) = delete;
  /// After each control tick: one repetition every `every_ticks` ticks.
  void after_tick();
  /// Medians over the repetitions so far, µs.
  Calibration result() const;
  size_t repetitions() const { return cpu_us_.size(); }

 private:
  void sample();
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
  int every_ticks_ = 8;
  int ticks_ = 0;
  std::vector<double> cpu_us_, wall_us_;
};

/// CPU time of the calling thread, s (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_s();
/// CPU time of process `pid` (all its threads), s; nullopt when the OS does not give it.
std::optional<double> process_cpu_s(int pid);

/// Percentiles of one per-tick time over a trial, µs.
struct TickTimeStats {
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

/// The controller's compute in one trial: the `compute` block of its record.
struct ControllerCompute {
  size_t ticks = 0;
  /// CPU time per tick: the trial's thread inside the controller's tick(), plus, for an
  /// external controller, its child process's CPU time over the same interval.
  TickTimeStats tick_cpu;
  /// Wall time per tick: tick() from call to return (an external controller's round trip).
  TickTimeStats tick_wall;
  bool includes_child_cpu = false;  ///< tick_cpu holds an external child's CPU time
  Calibration calibration;          ///< sampled on the trial's worker over the trial
  /// CPU time of the whole trial, s: the worker thread's from the start of the runner's run()
  /// to its end (terrain, world, physics, sensors, controller), plus an external child's ticks.
  double trial_cpu_s = 0.0;
};

/// Collects a trial's tick times (allocation-free per tick once reserved).
class TickTimer {
 public:
  explicit TickTimer(size_t expected_ticks = 0);
  /// Records one tick: `cpu_s` and `wall_s` its CPU and wall time, s.
  void add(double cpu_s, double wall_s);
  size_t ticks() const { return cpu_us_.size(); }
  /// The percentiles (Hyndman-Fan 7, as every percentile in the records); nullopt without ticks.
  std::optional<ControllerCompute> summary(const Calibration& calibration, bool includes_child_cpu,
                                           double trial_cpu_s) const;

 private:
  std::vector<double> cpu_us_;
  std::vector<double> wall_us_;
};

/// The record's `compute` block; null without ticks.
nlohmann::json compute_json(const std::optional<ControllerCompute>& compute);

/// The figures the summary and the gate read back from a record's `compute` block; nullopt
/// when the record has none (no tick ran, an older record) or it is malformed.
struct TrialCompute {
  double tick_cpu_p50_us = 0.0;
  double tick_cpu_p99_us = 0.0;
  double tick_cpu_max_us = 0.0;
  double tick_wall_p99_us = 0.0;
  double calibration_cpu_us = 0.0;
  double calibration_wall_us = 0.0;
  double trial_cpu_s = 0.0;
  /// A tick time on the reference machine: µs × reference / calibration (CPU).
  double normalised(double cpu_us) const {
    return cpu_us * kReferenceCalibrationUs / calibration_cpu_us;
  }
};
std::optional<TrialCompute> trial_compute(const nlohmann::json& record);

}  // namespace crawlbench::batch
