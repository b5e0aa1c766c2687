#pragma once
/// A TEST DOUBLE, not physics: fabricates a deterministic trajectory from a trial's seed and
/// its resolved YAML, so the batch and study layers (scheduler, outputs, resume, shards, isolation)
/// can be tested without the simulator. It reads:
///   terrain.height_m      obstacle height at x = 1 m (default 0.2)
///   terrain.behaviour     normal | throw | nan | diverge | hang (polls the
///                         context) | spin (never polls) | segv (default normal)
///   command.v_mps         forward speed (default 0.5)
///   physics.dt_s          step (default 0.01)
///   physics.work_per_step CPU work per step, in sin() calls (default 0), for benchmarks
///   physics.sleep_ms      wall time slept once per trial (default 0), to slow trials down
///   terrain.file          a file the trial "reads" (input_files), for the input hashes
/// Each trial draws a "capability" from its seed; obstacles above it tip the robot over.

#include "batch/trial.hpp"

namespace crawlbench::batch::testing {

class SyntheticRunner : public TrialRunner {
 public:
  TrialResult run(const Trial& trial, const TrialContext& context) const override;
  std::vector<std::filesystem::path> input_files(const Trial& trial) const override;
};

}  // namespace crawlbench::batch::testing
