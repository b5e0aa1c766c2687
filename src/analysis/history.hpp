#pragma once
/// The SQLite history of runs (`--db FILE.sqlite`): each run's metadata (run.json), its
/// per-scenario summary and its trials, and each gate's verdict, so that a gate can take its
/// baseline from the last passing run of the same suite. Schema: kHistorySchema, documented
/// in src/analysis/README.md, "History (SQLite)".

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "analysis/gate.hpp"

struct sqlite3;

namespace crawlbench::analysis {

/// The schema (CREATE TABLE statements), applied when a database is opened; version in
/// PRAGMA user_version (kHistorySchemaVersion).
extern const char* const kHistorySchema;
constexpr int kHistorySchemaVersion = 1;

/// An open history database. Not thread-safe; one per command.
class History {
 public:
  /// Opens (creating if needed) the database and applies the schema. Throws core::FileError
  /// if it cannot, or if it holds another schema version.
  explicit History(const std::filesystem::path& file);
  ~History();
  History(const History&) = delete;
  History& operator=(const History&) = delete;

  /// Appends the run in a results folder (run.json, trials.jsonl): one row in runs, one per
  /// scenario, one per trial, in one transaction. A run already there (the same run.json in
  /// the same folder: e.g. appended by `run --db` and again by `gate --db`, or resumed) is
  /// replaced in place, keeping its run_id and its gate verdicts. Returns its run_id.
  int64_t append_run(const std::filesystem::path& results_dir);

  /// Records a gate's verdict on a run (table gates; runs.gate_verdict is set to it).
  void record_gate(int64_t run_id, const GateReport& report);

  /// The last run of `suite` (by name) whose latest gate passed, other than `exclude_run_id`,
  /// with its trials; nullopt when there is none.
  std::optional<GateRun> last_passing_run(const std::string& suite, int64_t exclude_run_id);

 private:
  void exec(const std::string& sql);
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
};

}  // namespace crawlbench::analysis
