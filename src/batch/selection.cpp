#include "batch/selection.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "core/text.hpp"

namespace crawlbench::batch {

namespace {

/// The comma-separated patterns of a --filter, each without surrounding blanks.
std::vector<std::string> filter_patterns(const std::string& filter) {
  std::vector<std::string> patterns;
  size_t begin = 0;
  while (begin <= filter.size()) {
    const size_t end = std::min(filter.find(',', begin), filter.size());
    const size_t first = filter.find_first_not_of(" \t", begin);
    const size_t last = filter.find_last_not_of(" \t", end == 0 ? 0 : end - 1);
    if (first < end && last != std::string::npos && last >= first) {
      patterns.push_back(filter.substr(first, last - first + 1));
    }
    begin = end + 1;
  }
  return patterns;
}

}  // namespace

namespace {

uint64_t saturating_add(uint64_t a, uint64_t b) {
  return a > std::numeric_limits<uint64_t>::max() - b ? std::numeric_limits<uint64_t>::max()
                                                      : a + b;
}

/// The repetitions and trial count of a scenario under a selection's --trials.
uint64_t selected_count(const ScenarioSpec& scenario, const TrialSelection& selection) {
  ScenarioSpec counted;
  counted.trials = selection.trials.value_or(scenario.trials);
  counted.grid_points = scenario.grid_points;
  return counted.trial_count();
}

class TrialFilter {
 public:
  explicit TrialFilter(const std::string& filter) : patterns_(filter_patterns(filter)) {}
  bool empty() const { return patterns_.empty(); }
  bool matches_name(const std::string& scenario) const {
    return std::any_of(patterns_.begin(), patterns_.end(),
                       [&](const std::string& p) { return glob_match(p, scenario); });
  }
  /// False when no pattern can match a trial id ("name#index") without matching the name: a
  /// pattern without '#' or wildcards is a plain name. Spares matching 10^9 ids one by one.
  bool may_match_ids() const {
    return std::any_of(patterns_.begin(), patterns_.end(), [](const std::string& p) {
      return p.find_first_of("#*?[") != std::string::npos;
    });
  }
  bool selects(const std::string& scenario, const std::string& id) const {
    return empty() || matches_name(scenario) ||
           std::any_of(patterns_.begin(), patterns_.end(),
                       [&](const std::string& p) { return glob_match(p, id); });
  }

 private:
  std::vector<std::string> patterns_;
};

/// The one trial a --trial id names; it may lie beyond the suite's count (a trial of a run with
/// --trials N).
TrialRef named_trial(const SuiteSpec& suite, const std::string& id) {
  const auto hash = id.rfind('#');
  if (hash != std::string::npos) {
    const std::string name = id.substr(0, hash);
    for (size_t s = 0; s < suite.scenarios.size(); ++s) {
      if (suite.scenarios[s].name != name) continue;
      try {
        return {s, std::stoull(id.substr(hash + 1)), id};
      } catch (const std::exception&) {
      }
    }
  }
  throw core::InputError("no trial '" + id + "' in the suite");
}

uint64_t shard_share(uint64_t narrowed, const TrialSelection& selection) {
  if (selection.shard_count <= 1) return narrowed;
  if (narrowed <= selection.shard_index) return 0;
  return (narrowed - selection.shard_index - 1) / selection.shard_count + 1;
}

std::string too_many_trials(const SuiteSpec& suite, const TrialSelection& selection,
                            uint64_t count) {
  // The simulated time is bounded by each scenario's time limit (of its first trial).
  double simulated_s = 0.0;
  std::ostringstream per_scenario;
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const ScenarioSpec& scenario = suite.scenarios[s];
    const uint64_t n = selected_count(scenario, selection);
    per_scenario << (s ? ", " : "") << scenario.name << " " << n;
    try {
      simulated_s += static_cast<double>(n) *
                     make_trial(suite, {s, 0, trial_id(scenario.name, 0)}).success.time_limit_s;
    } catch (const std::exception&) {
    }
  }
  // About the closed loop's rate on rubble per core (src/sim/README.md); stairs run faster,
  // the LiDAR map slower.
  constexpr double kRealTimeFactorPerCore = 5.0;
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  const double hours = simulated_s / (kRealTimeFactorPerCore * cores) / 3600.0;
  std::ostringstream wall;
  wall.precision(3);
  if (hours < 48) {
    wall << hours << " hours";
  } else if (hours < 2 * 8766) {
    wall << hours / 24 << " days";
  } else {
    wall << hours / 8766 << " years";
  }
  std::ostringstream out;
  out.precision(3);
  out << "the selection holds " << (count == std::numeric_limits<uint64_t>::max() ? "over " : "")
      << count << " trials (" << per_scenario.str() << "); one run holds at most "
      << kMaxTrialsPerRun << " (its summary, the gate and merge read every record into memory). "
      << "Up to " << simulated_s << " s of simulated time: about " << wall.str() << " on this "
      << "machine's " << cores << " cores at " << kRealTimeFactorPerCore
      << "x real time per core. Narrow it with --trials N (repetitions of each grid point), "
      << "--filter or --shard, or use fewer grid values";
  return out.str();
}

}  // namespace

uint64_t for_each_trial(const SuiteSpec& suite, const TrialSelection& selection,
                        const std::function<void(const TrialRef&)>& visit) {
  uint64_t narrowed = 0, visited = 0;
  const auto offer = [&](TrialRef ref) {
    const bool mine =
        selection.shard_count <= 1 || narrowed % selection.shard_count == selection.shard_index;
    ++narrowed;
    if (!mine) return;
    ++visited;
    visit(ref);
  };
  if (!selection.trial_id.empty()) {
    offer(named_trial(suite, selection.trial_id));
    return visited;
  }
  const TrialFilter filter(selection.filter);
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const ScenarioSpec& scenario = suite.scenarios[s];
    const bool every_trial = filter.empty() || filter.matches_name(scenario.name);
    if (!every_trial && !filter.may_match_ids()) continue;
    const uint64_t count = selected_count(scenario, selection);
    for (uint64_t i = 0; i < count; ++i) {
      TrialRef ref{s, i, trial_id(scenario.name, i)};
      if (every_trial || filter.selects(scenario.name, ref.id)) offer(std::move(ref));
    }
  }
  if (!filter.empty() && narrowed == 0) {
    std::vector<std::string> names;
    for (const ScenarioSpec& scenario : suite.scenarios) names.push_back(scenario.name);
    throw core::InputError("--filter '" + selection.filter +
                           "' matches no scenario or trial (patterns: fnmatch globs over "
                           "scenario names and trial ids, comma-separated); the suite's "
                           "scenarios: " +
                           core::join(names, ", "));
  }
  return visited;
}

uint64_t count_trials(const SuiteSpec& suite, const TrialSelection& selection) {
  if (!selection.trial_id.empty()) return for_each_trial(suite, selection, [](const TrialRef&) {});
  const TrialFilter filter(selection.filter);
  uint64_t narrowed = 0;
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const ScenarioSpec& scenario = suite.scenarios[s];
    const uint64_t count = selected_count(scenario, selection);
    if (filter.empty() || filter.matches_name(scenario.name)) {
      narrowed = saturating_add(narrowed, count);
      continue;
    }
    if (!filter.may_match_ids()) continue;
    for (uint64_t i = 0; i < count; ++i) {
      if (filter.selects(scenario.name, trial_id(scenario.name, i))) ++narrowed;
    }
  }
  return shard_share(narrowed, selection);
}

std::vector<TrialRef> expand_trials(const SuiteSpec& suite, const TrialSelection& selection) {
  const uint64_t count = count_trials(suite, selection);
  if (count > kMaxTrialsPerRun) throw core::InputError(too_many_trials(suite, selection, count));
  std::vector<TrialRef> all;
  all.reserve(count);
  for_each_trial(suite, selection, [&all](const TrialRef& ref) { all.push_back(ref); });
  return all;
}

bool glob_match(const std::string& pattern, const std::string& text) {
  return fnmatch(pattern.c_str(), text.c_str(), 0) == 0;
}

std::pair<size_t, size_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  size_t i = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    i = std::stoul(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("junk");
    n = std::stoul(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw core::InputError("--shard expects I/N (e.g. 0/4), got '" + text + "'");
  }
  if (n == 0 || i >= n) {
    throw core::InputError("--shard I/N needs 0 <= I < N, got '" + text + "'");
  }
  return {i, n};
}

}  // namespace crawlbench::batch
