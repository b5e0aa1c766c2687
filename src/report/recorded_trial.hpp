#pragma once
/// A results folder of `crawlbench run` read back for pictures, replays and reports: its
/// records, its context (run.json), the suite as run (suite.yaml) and, per trial, the terrain
/// regenerated from the trial's seed, the robot model and the recorded trajectory. Robot link
/// poses at a recorded moment come from forward kinematics of the recorded base pose and
/// flipper angles (no physics is re-run).

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "batch/metrics.hpp"
#include "batch/suite.hpp"
#include "batch/trial.hpp"
#include "robot/robot_model.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::report {

/// Reads a trajectory CSV written by `crawlbench run --record` (columns in
/// src/study/README.md, "Trajectory columns"; found by header name). Throws core::FileError.
std::vector<batch::TrajectoryRow> read_trajectory_csv(const std::filesystem::path& file);

/// A loose piece's pose from time_s on (a row of trajectories/<trial>.debris.csv).
struct DebrisMove {
  double time_s = 0.0;
  batch::DebrisPose pose;
};

/// Reads the debris track written beside a trajectory (batch::debris_track_csv), in time
/// order. Throws core::FileError.
std::vector<DebrisMove> read_debris_track_csv(const std::filesystem::path& file);

/// Where every loose piece of `terrain` is at time t (s): its last recorded move at or before t,
/// else its start pose (as TerrainMesh::loose_pieces).
std::vector<core::Pose> debris_poses_at(const terrain::TerrainMesh& terrain,
                                        const std::vector<DebrisMove>& track, double t_s);

/// The recorded state at time t (s): positions, angles and flipper angles interpolated linearly
/// between the neighbouring rows (yaw the short way round), the mode of the earlier row; t is
/// clamped to the recorded span. `rows` must be non-empty and sorted by time.
batch::TrajectoryRow state_at(const std::vector<batch::TrajectoryRow>& rows, double t_s);

/// Pose of R (the root link) in W of a recorded row: position and Rz(yaw) Ry(pitch) Rx(roll).
core::Pose robot_pose_W(const batch::TrajectoryRow& row);
/// Pose of every link in W (as in RobotModel::links) at a recorded row: X_WR of the row times
/// the link poses of the model with the flippers at the recorded angles (other joints at 0).
std::vector<core::Pose> link_poses_W(const robot::RobotModel& model,
                                     const batch::TrajectoryRow& row);

/// One trial of a results folder, ready to draw.
struct RecordedTrial {
  batch::Trial trial;            ///< resolved from suite.yaml, as it was run
  nlohmann::json record;         ///< its line of trials.jsonl (null if absent)
  terrain::TerrainMesh terrain;  ///< regenerated: Rng(seed).stream("terrain")
  std::shared_ptr<const robot::RobotModel> robot;
  std::vector<batch::TrajectoryRow> trajectory;  ///< empty when none was recorded
  std::filesystem::path trajectory_file;         ///< where it is (or would be)
  std::vector<DebrisMove> debris_track;  ///< loose pieces' moves; empty if none moved or recorded
};

/// A results folder (see src/study/README.md, "Output folder").
class ResultsFolder {
 public:
  /// Reads run.json (optional) and trials.jsonl (required). Throws core::FileError.
  explicit ResultsFolder(std::filesystem::path dir);

  const std::filesystem::path& dir() const { return dir_; }
  /// run.json (empty object when the folder has none).
  const nlohmann::json& context() const { return context_; }
  /// summary.json (empty object when absent).
  const nlohmann::json& summary() const { return summary_; }
  /// trials.jsonl, in file order (sorted by the run).
  const std::vector<nlohmann::json>& records() const { return records_; }
  /// The record of a trial, or nullptr.
  const nlohmann::json* record(const std::string& trial_id) const;
  /// trajectories/<scenario>__<index>.csv of the trial, if it exists.
  std::optional<std::filesystem::path> trajectory_file(const std::string& trial_id) const;

  /// Regenerates a trial's terrain and loads its robot and trajectory. Throws core::InputError
  /// for an unknown trial id or a suite that cannot be read, core::FileError for a missing
  /// robot file, and, when `require_trajectory`, an InputError telling the user to run with
  /// --record when the trial has no trajectory.
  RecordedTrial load(const std::string& trial_id, bool require_trajectory) const;

 private:
  const batch::SuiteSpec& suite() const;
  std::shared_ptr<const robot::RobotModel> robot_model(const std::string& file) const;

  std::filesystem::path dir_;
  nlohmann::json context_;
  nlohmann::json summary_;
  std::vector<nlohmann::json> records_;
  mutable std::mutex mutex_;  // guards the lazily read suite and models
  mutable std::optional<batch::SuiteSpec> suite_;
  mutable std::map<std::filesystem::path, std::shared_ptr<const robot::RobotModel>> models_;
};

}  // namespace crawlbench::report
