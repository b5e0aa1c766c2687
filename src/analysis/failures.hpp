#pragma once
/// Failures grouped by mechanism: each failed trial's signature from its record (how it ended,
/// which way it tilted, what it rested on and on which terrain feature, the controller's mode, the
/// flippers that could not reach their targets), and the groups of trials with the same signature,
/// described in words. The summary lists them per scenario (aggregate.hpp); src/analysis/README.md,
/// "Failure signatures".

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace crawlbench::analysis {

/// What went wrong in one failed trial, as a few discrete features.
struct FailureSignature {
  /// The controller when the scenario sweeps or draws it (the record's parameters.controller),
  /// else "": trials of different controllers never share a group.
  std::string controller;
  std::string outcome;  ///< tipped_over, stuck, timeout, out_of_bounds, error
  /// At the end: "backwards" (nose up), "forwards", "onto its left", "onto its right", or
  /// "level" when both |roll| and |pitch| are below kLevelTilt_deg; "?" without an end state.
  std::string tilt;
  /// What touched something in the last second: "chassis" (hull or sensor), "flipper side
  /// plates", "belts only", "nothing" (in the air), "?".
  std::string resting_on;
  /// What of the terrain those parts touched, the most particular first: "loose piece",
  /// "rubble piece", "edge" (a step's edge, a nosing), "faces" (none of those); "nothing" or
  /// "?" with resting_on.
  std::string terrain;
  std::string mode;  ///< the controller's mode at the end ("" when it has none)
  /// The flippers more than kLagDeg short of their targets at the end: "none", "front", "rear",
  /// "left", "right", "all", or their names ("LF+RB").
  std::string flippers_short;
  /// For errors: the kind of error (the message up to its first number or colon).
  std::string error_kind;

  bool operator==(const FailureSignature&) const = default;
  auto operator<=>(const FailureSignature&) const = default;
  /// "tipped over backwards, in traversing mode, on its chassis, rear flippers short of their
  /// targets".
  std::string description() const;
  nlohmann::json to_json() const;
};

inline constexpr double kLevelTilt_deg = 25.0;
inline constexpr double kLagDeg = 15.0;

/// The signature of a record whose outcome is not success (nullopt for a success).
std::optional<FailureSignature> failure_signature(const nlohmann::json& record);

/// Failed trials that failed the same way: the same controller (where swept), outcome, tilt
/// direction, mode (and error kind). What touched and which flippers were short vary more from
/// trial to trial (the side plate that catches, the flipper that lags); they are counted within the
/// group and named in its description when most of its trials share them.
struct FailureCluster {
  FailureSignature signature;  ///< the group's outcome, tilt, mode, error kind; the details
                               ///< are the most common values of its members
  std::vector<const nlohmann::json*> members;  ///< in the order given
  /// The member whose end x is the median of the group's (ties: the first): one to look at.
  const nlohmann::json* representative = nullptr;
  std::map<std::string, size_t> resting_on;      ///< members per value
  std::map<std::string, size_t> terrain;         ///< members per value
  std::map<std::string, size_t> flippers_short;  ///< members per value
  /// "tipped over backwards, in traversing mode; the chassis touching in 20 of 24; all
  /// flippers short of their targets in 24 of 24".
  std::string description() const;
  /// The group's mechanism without the counted details ("tipped over backwards, in traversing
  /// mode"): what the gate compares between two runs.
  std::string mechanism() const;
};

/// A detail is named when at least this share of a group's members have it.
inline constexpr double kDetailShare = 0.6;

/// The failures among `records`, grouped by how they failed; the largest group first (ties: by
/// signature), so the order depends on the records only.
std::vector<FailureCluster> cluster_failures(const std::vector<const nlohmann::json*>& records);

/// The clusters as summary.json writes them: [{mechanism, description, signature, trials, share,
/// trial_ids, representative, end_x_m: {min, max}, resting_on: {value: trials}, terrain: {value:
/// trials}, flippers_short: {value: trials}}]; share is of the failures.
nlohmann::json failure_clusters_json(const std::vector<FailureCluster>& clusters);

}  // namespace crawlbench::analysis
