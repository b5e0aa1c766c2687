#include "batch/catalog.hpp"

namespace crawlbench::batch {

core::Catalog catalog() {
  return {
      {"distribution", "uniform", "{uniform: [a, b]}: a number drawn uniformly in [a, b)"},
      {"distribution", "normal",
       "{normal: [mu, sigma], clip: [a, b]}: a normal draw, optionally clamped to [a, b]"},
      {"distribution", "int", "{int: [a, b]}: an integer drawn uniformly in [a, b]"},
      {"distribution", "choice", "{choice: [v, ...]}: one of the values, equally likely"},
      {"distribution", "grid", "{grid: [v, ...]}: a sweep; grids form a Cartesian product"},
      {"outcome", "success", "the robot origin entered the goal region"},
      {"outcome", "tipped_over", "the tilt exceeded success.tilt_limit_deg"},
      {"outcome", "stuck", "less than stuck.distance_m of progress in stuck.window_s"},
      {"outcome", "timeout", "simulated time reached success.time_limit_s"},
      {"outcome", "out_of_bounds",
       "the robot origin left success.bounds or came within its reach of the terrain's edge"},
      {"outcome", "error",
       "NaN, divergence, an exception, the wall limit, a crash, or a start "
       "inside the goal"},
      {"record mode", "all", "--record all: a 20 Hz trajectory of every trial"},
      {"record mode", "failures", "--record failures: trajectories of trials that failed"},
      {"record mode", "none", "--record none: no trajectories (default)"},
  };
}

}  // namespace crawlbench::batch
