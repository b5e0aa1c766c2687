#pragma once
/// Which trials of a suite a run does: `--filter`, `--trials`, `--trial`, `--shard`, in the
/// canonical order (scenario order, then index). A function of the suite and the selection
/// only, never of threads or shards' timing. Reference: src/batch/README.md, "Trials".

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "batch/suite.hpp"

namespace crawlbench::batch {

/// Which trials to run.
struct TrialSelection {
  /// fnmatch globs (*, ?, [...]) over scenario names or trial ids, several separated by commas;
  /// empty = all. Matching nothing is an InputError.
  std::string filter;
  std::optional<uint64_t> trials;  ///< overrides every scenario's repetitions
  std::string trial_id;            ///< exactly this trial; empty = all
  size_t shard_index = 0;          ///< this shard, in [0, shard_count)
  size_t shard_count = 1;
};

/// The most trials one run, one results folder, may hold: its summary, the gate and merge read
/// every record into memory (a record is about 2 KB of JSON text and several times that parsed),
/// so a full folder needs some GB. Larger studies are split into suites or narrowed.
constexpr uint64_t kMaxTrialsPerRun = 1'000'000;

/// The trials of a suite in canonical order (scenario order, then index), narrowed by the
/// selection. Sharding takes every shard_count-th trial of the narrowed list. Throws InputError
/// when the selection holds more than kMaxTrialsPerRun trials, saying how long they would run.
std::vector<TrialRef> expand_trials(const SuiteSpec& suite, const TrialSelection& selection);

/// Calls `visit` with each trial expand_trials would return, in the same order, holding one at a
/// time (for listing a suite of any size), and returns how many there were. No limit.
uint64_t for_each_trial(const SuiteSpec& suite, const TrialSelection& selection,
                        const std::function<void(const TrialRef&)>& visit);

/// How many trials expand_trials would return, without listing them when no filter names trial
/// ids (a filter that does is matched id by id, in constant memory).
uint64_t count_trials(const SuiteSpec& suite, const TrialSelection& selection);

/// Shell-style glob (*, ?, [...]).
bool glob_match(const std::string& pattern, const std::string& text);

/// Parses "I/N" with 0 <= I < N; throws core::InputError.
std::pair<size_t, size_t> parse_shard(const std::string& text);

}  // namespace crawlbench::batch
