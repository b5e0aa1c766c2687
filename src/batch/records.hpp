#pragma once
/// Trial records (one JSON object per trial, the lines of trials.jsonl), trajectory files and
/// the CSV view. Records never hold NaN: undefined values are null. Field reference:
/// src/batch/README.md, "Trial records".

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "batch/trial.hpp"

namespace crawlbench::batch {

/// The fields of a record that depend on the machine and the moment, not on the inputs.
/// Everything else is byte-identical for the same binary and inputs.
const std::vector<std::string>& wall_time_fields();

/// The record of one finished trial.
nlohmann::json trial_record(const Trial& trial, const TrialResult& result);

/// The record of a trial that could not even be resolved (its drawn values broke a rule).
nlohmann::json unresolved_trial_record(const std::string& suite, const std::string& scenario,
                                       uint64_t index, uint64_t seed, const std::string& message);

/// A copy of `record` without wall_time_fields() and its `compute` block (tick times and
/// calibration, which vary like wall time), for comparisons.
nlohmann::json without_wall_time(nlohmann::json record);

/// One line of trials.jsonl (compact, '\n'-terminated).
std::string record_line(const nlohmann::json& record);

/// Whether `value` is an integer in [0, 2^64): what a seed, a count or a byte size must be in a
/// results file. Parsed text gives unsigned numbers; a document built in memory may hold
/// signed ones. A number beyond 2^64 parses as a double and is not one (converting it would
/// be undefined behaviour).
bool is_non_negative_integer(const nlohmann::json& value);

/// Reads one JSON file of a results folder (run.json, summary.json, a baseline). Throws
/// core::FileError naming the file when it is missing or not valid JSON.
nlohmann::json read_json_file(const std::filesystem::path& file);

/// Reads trials.jsonl. A last line cut short by a kill is dropped (counted in `dropped`);
/// a bad line elsewhere throws core::FileError naming the file and line.
std::vector<nlohmann::json> read_records(const std::filesystem::path& file,
                                         size_t* dropped = nullptr);

/// Sorts records by scenario (in `scenario_order`, unknown names last, alphabetical) and
/// trial index.
void sort_records(std::vector<nlohmann::json>& records,
                  const std::vector<std::string>& scenario_order);

/// Appends records to trials.jsonl, one line each, flushed to the kernel before returning,
/// so that a kill (even SIGKILL) loses only trials still in flight. Thread-safe.
class RecordWriter {
 public:
  explicit RecordWriter(const std::filesystem::path& file);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  void append(const nlohmann::json& record);

 private:
  std::mutex mutex_;
  int fd_ = -1;
  std::filesystem::path file_;
};

/// The CSV view of records: fixed identity columns, then every metric and parameter
/// (flattened with '.'), then the wall-time columns. RFC 4180 quoting.
std::string records_csv(const std::vector<nlohmann::json>& records);

/// Trajectory CSV text (columns in the README, "Trajectory columns").
std::string trajectory_csv(const std::vector<TrajectoryRow>& rows);

/// "scenario#3" -> "scenario__3.csv": a file name without shell-special characters.
std::string trajectory_file_name(const std::string& trial_id);

/// The loose debris' moves of a trajectory as CSV (time_s, piece, x_m, y_m, z_m, qw, qx, qy,
/// qz: the piece's pose in W from that time on), or "" when no piece moved.
std::string debris_track_csv(const std::vector<TrajectoryRow>& rows);
/// trajectories/<name>.debris.csv beside the trajectory of a trial.
std::string debris_track_file_name(const std::string& trial_id);

}  // namespace crawlbench::batch
