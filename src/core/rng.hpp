#pragma once
/// Seeded random streams. No global RNG: every consumer gets its own stream, derived from
/// (suite seed, scenario name, trial index, purpose) only, so results never depend on threads,
/// shards or the order in which trials finish. The generator and the distributions are written
/// here (not std:: distributions, whose output differs between standard libraries), so a seed
/// gives the same numbers on every platform.

#include <array>
#include <cstdint>
#include <string_view>

namespace crawlbench::core {

inline constexpr uint64_t kFnv1aOffsetBasis = 0xCBF29CE484222325ull;
/// 64-bit FNV-1a of a string: stable across platforms and builds. Chunks hash as the whole
/// does when each continues from the previous one's result (`basis`).
uint64_t hash_string(std::string_view text, uint64_t basis = kFnv1aOffsetBasis);

/// Mixes values into a seed (SplitMix64 finaliser); order matters.
uint64_t mix_seed(uint64_t a, uint64_t b);

/// The seed of one trial: a function of the suite seed, the scenario name and the trial index.
uint64_t trial_seed(uint64_t suite_seed, std::string_view scenario, uint64_t trial_index);

/// xoshiro256** generator with portable distributions.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  /// An independent stream for one purpose ("terrain", "lidar_noise", ...), derived from this
  /// stream's seed and the purpose name, not from how many numbers were drawn.
  Rng stream(std::string_view purpose) const;

  uint64_t next_u64();
  /// Uniform in [0, 1), 53 random bits.
  double uniform();
  /// Uniform in [a, b).
  double uniform(double a, double b);
  /// Uniform integer in [a, b] (both inclusive).
  int64_t uniform_int(int64_t a, int64_t b);
  /// Standard normal (Marsaglia polar method).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

  uint64_t seed() const { return seed_; }

 private:
  uint64_t seed_;
  std::array<uint64_t, 4> state_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace crawlbench::core
