#include "analysis/history.hpp"

#include <sqlite3.h>

#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>

#include "analysis/aggregate.hpp"
#include "batch/records.hpp"
#include "batch/run_context.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace crawlbench::analysis {

using batch::hash_hex;
using batch::read_records;
using batch::read_run_context;
using batch::scenario_order_of_context;
using batch::sort_records;
using batch::statistics_of_context;
using batch::StatisticsConfig;
using batch::to_string;
using batch::trial_id;
using core::mean;

// Kept in step with src/analysis/README.md, "History (SQLite)". Units are in the column names;
// seeds are decimal text because they are unsigned 64-bit and SQLite's INTEGER is signed.
const char* const kHistorySchema = R"sql(
CREATE TABLE IF NOT EXISTS runs (
  run_id        INTEGER PRIMARY KEY AUTOINCREMENT,  -- order of appending
  run_key       TEXT NOT NULL UNIQUE,  -- FNV-1a hex of run.json and results_dir: one row a run
  suite         TEXT NOT NULL,
  suite_hash    TEXT NOT NULL,
  seed          TEXT NOT NULL,         -- the suite seed, decimal (unsigned 64-bit)
  version       TEXT, revision TEXT, build_type TEXT,
  started_at    TEXT,                  -- UTC, ISO 8601, from run.json
  host          TEXT, command_line TEXT,
  results_dir   TEXT NOT NULL,         -- absolute path when appended
  appended_at   TEXT NOT NULL,         -- UTC, ISO 8601
  trials        INTEGER NOT NULL, successes INTEGER NOT NULL, errors INTEGER NOT NULL,
  gate_verdict  TEXT CHECK (gate_verdict IN ('pass', 'fail')),  -- latest gate; NULL: not gated
  context_json  TEXT NOT NULL          -- run.json
);
CREATE TABLE IF NOT EXISTS scenarios (
  run_id        INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  position      INTEGER NOT NULL,      -- 0-based, suite order
  scenario      TEXT NOT NULL,
  trials        INTEGER NOT NULL, successes INTEGER NOT NULL, errors INTEGER NOT NULL,
  success_rate  REAL,
  success_lower REAL, success_upper REAL,  -- Wilson interval at interval_confidence
  interval_confidence REAL,
  reliability   REAL,                  -- demonstrated (Clopper-Pearson lower bound)
  reliability_confidence REAL,
  collision_rate REAL,                 -- hull collisions per trial
  trials_with_collision INTEGER,
  p95_max_tilt_rad REAL, p95_max_abs_pitch_rad REAL, p95_max_abs_roll_rad REAL,
  time_to_goal_mean_s REAL,
  wall_time_s   REAL,
  summary_json  TEXT NOT NULL,         -- the scenario's object in summary.json
  PRIMARY KEY (run_id, scenario)
);
CREATE TABLE IF NOT EXISTS trials (
  run_id        INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  trial_id      TEXT NOT NULL,         -- scenario#index
  scenario      TEXT NOT NULL,
  trial_index   INTEGER NOT NULL,
  seed          TEXT NOT NULL,         -- decimal (unsigned 64-bit)
  outcome       TEXT NOT NULL,         -- success, tipped_over, stuck, timeout, out_of_bounds, error
  message       TEXT,
  sim_time_s REAL, time_to_goal_s REAL, distance_made_good_m REAL,
  max_tilt_rad REAL, max_abs_pitch_rad REAL, max_abs_roll_rad REAL,
  hull_collisions INTEGER, flipper_frontal_impacts INTEGER, joint_energy_J REAL,
  wall_time_s   REAL,
  parameters_json TEXT NOT NULL,       -- key path -> drawn value
  record_json   TEXT NOT NULL,         -- the whole line of trials.jsonl
  PRIMARY KEY (run_id, trial_id)
);
CREATE TABLE IF NOT EXISTS gates (
  gate_id       INTEGER PRIMARY KEY AUTOINCREMENT,
  run_id        INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  gated_at      TEXT NOT NULL,         -- UTC, ISO 8601
  verdict       TEXT NOT NULL CHECK (verdict IN ('pass', 'fail')),
  baseline      TEXT,                  -- what it compared with; NULL: rules only
  confidence    REAL,
  checks        INTEGER NOT NULL, failed INTEGER NOT NULL,
  report_json   TEXT NOT NULL          -- gate.json
);
CREATE INDEX IF NOT EXISTS runs_by_suite ON runs(suite, run_id);
)sql";

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A prepared statement: binds by position (1-based), steps, finalises on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const fs::path& file) : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& text(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& integer(int i, int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  /// A JSON number (or null) as REAL, an integer-valued one as INTEGER where asked.
  Statement& number(int i, const json& v) {
    if (v.is_number_integer()) {
      sqlite3_bind_int64(stmt_, i, v.get<int64_t>());
    } else if (v.is_number() && std::isfinite(v.get<double>())) {
      sqlite3_bind_double(stmt_, i, v.get<double>());
    } else {
      sqlite3_bind_null(stmt_, i);
    }
    return *this;
  }
  Statement& null(int i) {
    sqlite3_bind_null(stmt_, i);
    return *this;
  }
  /// Steps once; true while a row is available.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
    return false;
  }
  void run() {
    step();
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  int64_t column_integer(int i) { return sqlite3_column_int64(stmt_, i); }
  std::string column_text(int i) {
    const auto* p = sqlite3_column_text(stmt_, i);
    return p ? reinterpret_cast<const char*>(p) : "";
  }

 private:
  [[noreturn]] void fail(const char* what) {
    throw core::FileError(file_.string() + ": SQLite " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  fs::path file_;
};

json metric(const json& record, const char* key) {
  if (!record.contains("metrics")) return nullptr;
  return record["metrics"].value(key, json());
}

json at_path(const json& j, std::initializer_list<const char*> keys) {
  const json* p = &j;
  for (const char* k : keys) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return *p;
}

std::string seed_text(const json& seed) {
  if (seed.is_number_unsigned()) return std::to_string(seed.get<uint64_t>());
  if (seed.is_number_integer()) return std::to_string(seed.get<int64_t>());
  return seed.is_string() ? seed.get<std::string>() : "0";
}

}  // namespace

History::History(const fs::path& file) : file_(file) {
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw core::FileError("cannot open the history database " + file.string() + ": " + message);
  }
  sqlite3_busy_timeout(db_, 10000);  // ms: another crawlbench may be appending
  try {
    exec("PRAGMA foreign_keys = ON");
    int64_t found = 0;
    {
      Statement version(db_, "PRAGMA user_version", file_);
      if (version.step()) found = version.column_integer(0);
    }
    if (found != 0 && found != kHistorySchemaVersion) {
      throw core::FileError(file.string() + " holds history schema version " +
                            std::to_string(found) + "; this crawlbench writes version " +
                            std::to_string(kHistorySchemaVersion));
    }
    exec(std::string("BEGIN; ") + kHistorySchema +
         "PRAGMA user_version = " + std::to_string(kHistorySchemaVersion) + "; COMMIT;");
  } catch (...) {
    sqlite3_close(db_);  // the destructor does not run for a constructor that throws
    db_ = nullptr;
    throw;
  }
}

History::~History() { sqlite3_close(db_); }

void History::exec(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw core::FileError(file_.string() + ": SQLite: " + text);
  }
}

int64_t History::append_run(const fs::path& results_dir) {
  const json context = read_run_context(results_dir);
  std::vector<json> records = read_records(results_dir / "trials.jsonl");
  const auto order = scenario_order_of_context(context);
  sort_records(records, order);
  const StatisticsConfig stats = statistics_of_context(context);
  const json summary = summarize(records, order, stats);
  // run.json alone does not tell two runs started in the same second apart; with the folder
  // it does, and `run --db` then `gate --db` on one folder still find the same row.
  const std::string results = fs::absolute(results_dir).lexically_normal().string();
  const std::string run_key = hash_hex(context.dump() + "\n" + results);
  const json& overall = summary["overall"];

  exec("BEGIN IMMEDIATE");
  try {
    int64_t run_id = 0;
    {
      Statement find(db_, "SELECT run_id FROM runs WHERE run_key = ?", file_);
      find.text(1, run_key);
      if (find.step()) run_id = find.column_integer(0);
    }
    if (run_id) {
      for (const char* sql :
           {"DELETE FROM trials WHERE run_id = ?", "DELETE FROM scenarios WHERE run_id = ?"}) {
        Statement del(db_, sql, file_);
        del.integer(1, run_id).run();
      }
      Statement update(db_,
                       "UPDATE runs SET results_dir = ?, appended_at = ?, trials = ?, "
                       "successes = ?, errors = ? WHERE run_id = ?",
                       file_);
      update.text(1, results)
          .text(2, core::utc_timestamp())
          .number(3, overall["trials"])
          .number(4, overall["successes"])
          .number(5, overall["errors"])
          .integer(6, run_id)
          .run();
    } else {
      Statement insert(db_,
                       "INSERT INTO runs (run_key, suite, suite_hash, seed, version, revision, "
                       "build_type, started_at, host, command_line, results_dir, appended_at, "
                       "trials, successes, errors, context_json) "
                       "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                       file_);
      insert.text(1, run_key)
          .text(2, context.value("suite", ""))
          .text(3, context.value("suite_hash", ""))
          .text(4, seed_text(context.value("seed", json(0))))
          .text(5, context.value("version", ""))
          .text(6, context.value("revision", ""))
          .text(7, context.value("build_type", ""))
          .text(8, context.value("started_at", ""))
          .text(9, context.value("host", ""))
          .text(10, context.value("command_line", ""))
          .text(11, results)
          .text(12, core::utc_timestamp())
          .number(13, overall["trials"])
          .number(14, overall["successes"])
          .number(15, overall["errors"])
          .text(16, context.dump())
          .run();
      run_id = sqlite3_last_insert_rowid(db_);
    }
    Statement scenario(db_,
                       "INSERT INTO scenarios (run_id, position, scenario, trials, successes, "
                       "errors, success_rate, success_lower, success_upper, "
                       "interval_confidence, reliability, reliability_confidence, "
                       "collision_rate, trials_with_collision, p95_max_tilt_rad, "
                       "p95_max_abs_pitch_rad, p95_max_abs_roll_rad, time_to_goal_mean_s, "
                       "wall_time_s, summary_json) "
                       "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                       file_);
    int64_t position = 0;
    for (const json& s : summary["scenarios"]) {
      json compact = s;
      compact.erase("parameters");  // the bins: derivable from the trials, and large
      scenario.integer(1, run_id)
          .integer(2, position++)
          .text(3, s.value("scenario", ""))
          .number(4, s["trials"])
          .number(5, s["successes"])
          .number(6, s["errors"])
          .number(7, s["success_rate"])
          .number(8, at_path(s, {"success_interval", "lower"}))
          .number(9, at_path(s, {"success_interval", "upper"}))
          .number(10, at_path(s, {"success_interval", "confidence"}))
          .number(11, at_path(s, {"reliability", "demonstrated"}))
          .number(12, at_path(s, {"reliability", "confidence"}))
          .number(13, s["collision_rate"])
          .number(14, s["trials_with_collision"])
          .number(15, at_path(s, {"tilt", "max_tilt_rad", "p95"}))
          .number(16, at_path(s, {"tilt", "max_abs_pitch_rad", "p95"}))
          .number(17, at_path(s, {"tilt", "max_abs_roll_rad", "p95"}))
          .number(18, at_path(s, {"time_to_goal_s", "mean"}))
          .number(19, s["wall_time_s"])
          .text(20, compact.dump())
          .run();
    }
    Statement trial(db_,
                    "INSERT INTO trials (run_id, trial_id, scenario, trial_index, seed, outcome, "
                    "message, sim_time_s, time_to_goal_s, distance_made_good_m, max_tilt_rad, "
                    "max_abs_pitch_rad, max_abs_roll_rad, hull_collisions, "
                    "flipper_frontal_impacts, joint_energy_J, wall_time_s, parameters_json, "
                    "record_json) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                    file_);
    for (const json& r : records) {
      trial.integer(1, run_id)
          .text(2, r.value("trial_id", ""))
          .text(3, r.value("scenario", ""))
          .number(4, r.value("trial_index", json(0)))
          .text(5, seed_text(r.value("seed", json(0))))
          .text(6, r.value("outcome", "error"))
          .text(7, r.value("message", ""))
          .number(8, metric(r, "sim_time_s"))
          .number(9, metric(r, "time_to_goal_s"))
          .number(10, metric(r, "distance_made_good_m"))
          .number(11, metric(r, "max_tilt_rad"))
          .number(12, metric(r, "max_abs_pitch_rad"))
          .number(13, metric(r, "max_abs_roll_rad"))
          .number(14, metric(r, "hull_collisions"))
          .number(15, metric(r, "flipper_frontal_impacts"))
          .number(16, metric(r, "joint_energy_J"))
          .number(17, r.value("wall_time_s", json()))
          .text(18, r.value("parameters", json::object()).dump())
          .text(19, r.dump())
          .run();
    }
    exec("COMMIT");
    return run_id;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void History::record_gate(int64_t run_id, const GateReport& report) {
  const std::string verdict = report.passed ? "pass" : "fail";
  exec("BEGIN IMMEDIATE");
  try {
    Statement insert(db_,
                     "INSERT INTO gates (run_id, gated_at, verdict, baseline, confidence, checks, "
                     "failed, report_json) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                     file_);
    insert.integer(1, run_id).text(2, core::utc_timestamp()).text(3, verdict);
    if (report.baseline.empty()) {
      insert.null(4);
    } else {
      insert.text(4, report.baseline);
    }
    insert.number(5, report.confidence)
        .integer(6, static_cast<int64_t>(report.checks.size()))
        .integer(7, static_cast<int64_t>(report.failed()))
        .text(8, gate_json(report).dump())
        .run();
    Statement update(db_, "UPDATE runs SET gate_verdict = ? WHERE run_id = ?", file_);
    update.text(1, verdict).integer(2, run_id).run();
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::optional<GateRun> History::last_passing_run(const std::string& suite, int64_t exclude_run_id) {
  int64_t run_id = 0;
  json context;
  {
    Statement find(db_,
                   "SELECT run_id, context_json FROM runs WHERE suite = ? AND gate_verdict = "
                   "'pass' AND run_id != ? ORDER BY run_id DESC LIMIT 1",
                   file_);
    find.text(1, suite).integer(2, exclude_run_id);
    if (!find.step()) return std::nullopt;
    run_id = find.column_integer(0);
    context = json::parse(find.column_text(1), nullptr, false);
  }
  if (context.is_discarded()) {
    throw core::FileError(file_.string() + ": run " + std::to_string(run_id) +
                          " has a broken context_json");
  }
  std::vector<json> records;
  Statement trials(db_, "SELECT record_json FROM trials WHERE run_id = ? ORDER BY rowid", file_);
  trials.integer(1, run_id);
  while (trials.step()) {
    json r = json::parse(trials.column_text(0), nullptr, false);
    if (r.is_discarded()) {
      throw core::FileError(file_.string() + ": run " + std::to_string(run_id) +
                            " has a broken record_json");
    }
    records.push_back(std::move(r));
  }
  GateRun run = gate_run_from_records(context, records);
  run.source = "db:" + file_.string() + "#run " + std::to_string(run_id);
  return run;
}

}  // namespace crawlbench::analysis
