#include "report/recorded_trial.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "batch/distributions.hpp"
#include "batch/records.hpp"
#include "batch/run_context.hpp"
#include "batch/selection.hpp"
#include "core/config_reader.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "core/robot_part.hpp"
#include "robot/robot_config.hpp"
#include "terrain/terrain_spec.hpp"

#ifndef CRAWLBENCH_SOURCE_TREE
#define CRAWLBENCH_SOURCE_TREE ""
#endif

namespace crawlbench::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Splits one CSV line (RFC 4180: quoted fields may hold commas and doubled quotes).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

// An older or partial results folder may lack run.json or summary.json: the report says less.
json read_json_if_exists(const fs::path& file) {
  return fs::exists(file) ? batch::read_json_file(file) : json::object();
}

}  // namespace

namespace {

/// A CSV file with a header, read row by row; columns are found by name, so files with more
/// or reordered columns read the same. Errors name the file, the line and the column.
class CsvReader {
 public:
  CsvReader(const fs::path& file, const std::string& what) : file_(file), in_(file) {
    if (!in_) throw core::FileError("cannot read " + what + " '" + file.string() + "'");
    std::string line;
    if (!std::getline(in_, line))
      throw core::FileError(file.string() + ": empty " + what + " file");
    header_ = split_csv(line);
  }
  size_t column(const std::string& name) const {
    const auto it = std::find(header_.begin(), header_.end(), name);
    if (it == header_.end()) {
      throw core::FileError(file_.string() + ": no column '" + name + "' in the header");
    }
    return static_cast<size_t>(it - header_.begin());
  }
  /// Reads the next non-empty row; false at the end.
  bool next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      if (line.empty()) continue;
      fields_ = split_csv(line);
      if (fields_.size() != header_.size()) {
        throw core::FileError(file_.string() + ":" + std::to_string(line_number_) + ": " +
                              std::to_string(fields_.size()) + " fields, header has " +
                              std::to_string(header_.size()));
      }
      return true;
    }
    return false;
  }
  const std::string& text(size_t c) const { return fields_[c]; }
  double number(size_t c) const {
    try {
      return std::stod(fields_[c]);
    } catch (const std::exception&) {
      throw core::FileError(file_.string() + ":" + std::to_string(line_number_) + ": column '" +
                            header_[c] + "' is not a number ('" + fields_[c] + "')");
    }
  }

 private:
  fs::path file_;
  std::ifstream in_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  int line_number_ = 1;
};

}  // namespace

std::vector<batch::TrajectoryRow> read_trajectory_csv(const fs::path& file) {
  CsvReader csv(file, "trajectory");
  const size_t c_time = csv.column("time_s");
  const size_t c_pos[3] = {csv.column("x_m"), csv.column("y_m"), csv.column("z_m")};
  const size_t c_rpy[3] = {csv.column("roll_rad"), csv.column("pitch_rad"), csv.column("yaw_rad")};
  size_t c_angle[4], c_target[4];
  for (int f = 0; f < 4; ++f) {
    c_angle[f] = csv.column(std::string("angle_") + core::kFlipperNames[f] + "_rad");
    c_target[f] = csv.column(std::string("target_") + core::kFlipperNames[f] + "_rad");
  }
  const size_t c_mode = csv.column("mode");
  std::vector<batch::TrajectoryRow> rows;
  while (csv.next()) {
    batch::TrajectoryRow r;
    r.time_s = csv.number(c_time);
    r.p_WR = core::Vec3(csv.number(c_pos[0]), csv.number(c_pos[1]), csv.number(c_pos[2]));
    r.roll_rad = csv.number(c_rpy[0]);
    r.pitch_rad = csv.number(c_rpy[1]);
    r.yaw_rad = csv.number(c_rpy[2]);
    for (int k = 0; k < 4; ++k) {
      r.joint_angle_rad[k] = csv.number(c_angle[k]);
      r.joint_target_rad[k] = csv.number(c_target[k]);
    }
    r.mode = csv.text(c_mode);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<DebrisMove> read_debris_track_csv(const fs::path& file) {
  CsvReader csv(file, "debris track");
  const size_t c_time = csv.column("time_s");
  const size_t c_piece = csv.column("piece");
  const size_t c_pos[3] = {csv.column("x_m"), csv.column("y_m"), csv.column("z_m")};
  const size_t c_q[4] = {csv.column("qw"), csv.column("qx"), csv.column("qy"), csv.column("qz")};
  std::vector<DebrisMove> moves;
  while (csv.next()) {
    DebrisMove m;
    m.time_s = csv.number(c_time);
    m.pose.piece = static_cast<int>(csv.number(c_piece));
    m.pose.X_WP.translation() =
        core::Vec3(csv.number(c_pos[0]), csv.number(c_pos[1]), csv.number(c_pos[2]));
    m.pose.X_WP.linear() = Eigen::Quaterniond(csv.number(c_q[0]), csv.number(c_q[1]),
                                              csv.number(c_q[2]), csv.number(c_q[3]))
                               .normalized()
                               .toRotationMatrix();
    moves.push_back(m);
  }
  return moves;
}

std::vector<core::Pose> debris_poses_at(const terrain::TerrainMesh& terrain,
                                        const std::vector<DebrisMove>& track, double t_s) {
  std::vector<core::Pose> X_WP;
  for (const terrain::LoosePiece& piece : terrain.loose_pieces) X_WP.push_back(piece.X_WP);
  for (const DebrisMove& m : track) {  // in time order: the last move at or before t wins
    if (m.time_s > t_s + 1e-9) break;
    if (m.pose.piece >= 0 && m.pose.piece < static_cast<int>(X_WP.size())) {
      X_WP[m.pose.piece] = m.pose.X_WP;
    }
  }
  return X_WP;
}

batch::TrajectoryRow state_at(const std::vector<batch::TrajectoryRow>& rows, double t_s) {
  if (rows.empty()) throw std::invalid_argument("state_at: empty trajectory");
  if (t_s <= rows.front().time_s) return rows.front();
  if (t_s >= rows.back().time_s) return rows.back();
  const auto upper =
      std::upper_bound(rows.begin(), rows.end(), t_s,
                       [](double t, const batch::TrajectoryRow& r) { return t < r.time_s; });
  const batch::TrajectoryRow& b = *upper;
  const batch::TrajectoryRow& a = *(upper - 1);
  const double span = b.time_s - a.time_s;
  const double u = span > 0 ? (t_s - a.time_s) / span : 0.0;
  auto mix = [u](double x, double y) { return x + u * (y - x); };
  batch::TrajectoryRow r = a;
  r.time_s = t_s;
  r.p_WR = a.p_WR + u * (b.p_WR - a.p_WR);
  r.roll_rad = a.roll_rad + u * core::wrap_angle(b.roll_rad - a.roll_rad);
  r.pitch_rad = mix(a.pitch_rad, b.pitch_rad);
  r.yaw_rad = a.yaw_rad + u * core::wrap_angle(b.yaw_rad - a.yaw_rad);
  for (int k = 0; k < 4; ++k) {
    r.joint_angle_rad[k] = mix(a.joint_angle_rad[k], b.joint_angle_rad[k]);
    r.joint_target_rad[k] = mix(a.joint_target_rad[k], b.joint_target_rad[k]);
  }
  return r;
}

core::Pose robot_pose_W(const batch::TrajectoryRow& row) {
  return core::make_pose(row.p_WR, row.roll_rad, row.pitch_rad, row.yaw_rad);
}

std::vector<core::Pose> link_poses_W(const robot::RobotModel& model,
                                     const batch::TrajectoryRow& row) {
  std::vector<double> q(model.joints.size(), 0.0);
  for (int f = 0; f < 4; ++f) {
    const int joint = model.flipper_joints[f];
    if (joint >= 0) q[joint] = row.joint_angle_rad[f];
  }
  std::vector<core::Pose> X = model.link_poses_root(q);
  const core::Pose X_WR = robot_pose_W(row);
  for (core::Pose& X_L : X) X_L = X_WR * X_L;
  return X;
}

ResultsFolder::ResultsFolder(fs::path dir) : dir_(std::move(dir)) {
  const fs::path records_file = dir_ / "trials.jsonl";
  if (!fs::exists(records_file)) {
    throw core::FileError(dir_.string() + " is not a results folder of crawlbench run (no " +
                          "trials.jsonl)");
  }
  records_ = batch::read_records(records_file);
  context_ = fs::exists(dir_ / "run.json") ? batch::read_run_context(dir_) : json::object();
  summary_ = read_json_if_exists(dir_ / "summary.json");
}

const json* ResultsFolder::record(const std::string& trial_id) const {
  for (const json& r : records_) {
    if (r.value("trial_id", "") == trial_id) return &r;
  }
  return nullptr;
}

std::optional<fs::path> ResultsFolder::trajectory_file(const std::string& trial_id) const {
  const fs::path file = dir_ / "trajectories" / batch::trajectory_file_name(trial_id);
  if (fs::exists(file)) return file;
  return std::nullopt;
}

const batch::SuiteSpec& ResultsFolder::suite() const {
  if (suite_) return *suite_;
  // suite.yaml holds the suite as run: per scenario its name, trials, terrain_name and the
  // merged trial document (distributions still in it). That is what make_trial needs; the
  // suite reader is not used because the file is a record, not a suite to edit.
  const fs::path file = dir_ / "suite.yaml";
  if (!fs::exists(file)) {
    throw core::FileError(dir_.string() + ": no suite.yaml (the suite as run), so its " +
                          "terrains cannot be regenerated");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw core::FileError(file.string() + ": not readable YAML: " + e.what());
  }
  batch::SuiteSpec spec;
  spec.file = file;
  try {
    spec.name = root["name"].as<std::string>("");
    spec.seed = root["seed"].as<uint64_t>(0);
    for (const YAML::Node& s : root["scenarios"]) {
      batch::ScenarioSpec scenario;
      scenario.name = s["name"].as<std::string>("");
      scenario.trials = s["trials"].as<uint64_t>(1);
      scenario.terrain_name = s["terrain_name"].as<std::string>("");
      if (!s["trial_document"].IsMap()) {
        throw core::FileError(file.string() + ": scenario '" + scenario.name +
                              "' has no trial_document (written by another crawlbench version?)");
      }
      scenario.document = s["trial_document"];
      scenario.document_yaml = batch::emit_yaml(scenario.document);
      scenario.grid_axes = batch::find_grid_axes(scenario.document);
      scenario.grid_points = batch::grid_point_count(scenario.grid_axes);
      spec.scenarios.push_back(std::move(scenario));
    }
  } catch (const YAML::Exception& e) {
    throw core::FileError(file.string() + ": not a suite as run: " + e.what());
  }
  suite_ = std::move(spec);
  return *suite_;
}

std::shared_ptr<const robot::RobotModel> ResultsFolder::robot_model(const std::string& file) const {
  // The robot path is relative to the suite's folder: try the results folder (and its
  // parents), then the folder of the suite file that was run (run.json; relative to the
  // current folder if it was given relative), then the source tree this binary was built from.
  std::vector<fs::path> bases = {dir_};
  const std::string suite_file = context_.value("suite_file", "");
  if (!suite_file.empty()) bases.push_back(fs::absolute(suite_file).parent_path());
  if (std::string(CRAWLBENCH_SOURCE_TREE).size() > 0) bases.push_back(CRAWLBENCH_SOURCE_TREE);
  fs::path resolved;
  for (size_t i = 0; i < bases.size() && resolved.empty(); ++i) {
    try {
      resolved = core::resolve_data_path(file, bases[i]);
    } catch (const core::FileError&) {
      if (i + 1 == bases.size()) throw;
    }
  }
  resolved = fs::canonical(resolved);
  auto it = models_.find(resolved);
  if (it != models_.end()) return it->second;
  auto model = std::make_shared<const robot::RobotModel>(robot::load_robot(resolved));
  models_.emplace(resolved, model);
  return model;
}

RecordedTrial ResultsFolder::load(const std::string& trial_id, bool require_trajectory) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const batch::SuiteSpec& spec = suite();
  std::vector<batch::TrialRef> refs;
  const json* searched = record(trial_id);
  if (searched && searched->contains("search")) {
    // A trial of `crawlbench frontier`: its index and the values the search set are in its
    // record, not in the suite.
    batch::TrialRef ref;
    ref.id = trial_id;
    ref.index = searched->value("trial_index", uint64_t{0});
    const std::string scenario = searched->value("scenario", "");
    for (size_t s = 0; s < spec.scenarios.size(); ++s) {
      if (spec.scenarios[s].name == scenario) ref.scenario = s;
    }
    for (const auto& [key, value] : (*searched)["search"].items()) {
      ref.overrides.push_back({key, value.get<double>()});
    }
    refs.push_back(ref);
  } else {
    batch::TrialSelection selection;
    selection.trial_id = trial_id;
    refs = batch::expand_trials(spec, selection);
  }
  if (refs.size() != 1) {
    throw core::InputError("no trial '" + trial_id + "' in " + (dir_ / "suite.yaml").string() +
                           " (ids are SCENARIO#INDEX)");
  }
  RecordedTrial out;
  out.trial = batch::make_trial(spec, refs.front());
  if (const json* r = record(trial_id)) {
    out.record = *r;
    // The record names the hash of the resolved trial document that was run: a different
    // hash means this suite.yaml would not give the same terrain and start.
    const std::string hash = r->value("scenario_hash", "");
    if (!hash.empty() && hash != out.trial.scenario_hash) {
      throw core::InputError("trial '" + trial_id + "': " + (dir_ / "suite.yaml").string() +
                             " resolves it to a different document than was run (hash " +
                             out.trial.scenario_hash + ", record " + hash + ")");
    }
  }
  out.trajectory_file = dir_ / "trajectories" / batch::trajectory_file_name(trial_id);
  if (fs::exists(out.trajectory_file)) {
    out.trajectory = read_trajectory_csv(out.trajectory_file);
  }
  const fs::path debris_file = dir_ / "trajectories" / batch::debris_track_file_name(trial_id);
  if (fs::exists(debris_file)) out.debris_track = read_debris_track_csv(debris_file);
  if (require_trajectory && out.trajectory.empty()) {
    throw core::InputError("trial '" + trial_id + "' has no recorded trajectory (" +
                           out.trajectory_file.string() +
                           "); run it again with --record: crawlbench run SUITE --trial '" +
                           trial_id + "' --record all -o DIR");
  }

  // The terrain and robot blocks, read strictly as the runner reads them.
  auto document = batch::load_trial_document(out.trial);
  const core::ConfigNode root = document->root();
  for (const auto& entry : root.yaml()) {
    const std::string key = entry.first.as<std::string>();
    if (key != "terrain" && key != "robot") root.allow(key);
  }
  terrain::TerrainSpec terrain_spec;
  if (root.require("terrain")) terrain_spec = terrain::read_terrain_spec(root.child("terrain"));
  std::string robot_file = std::string(robot::kDefaultRobotFile);
  const core::ConfigNode robot_node = root.child("robot");
  if (robot_node.is_scalar()) {
    robot_file = robot_node.as_string().value_or(robot_file);
  } else if (robot_node.exists()) {
    robot_node.read("file", robot_file);
    robot_node.allow("mass_scale");  // changes masses, not geometry
  }
  document->finish();
  core::Rng terrain_rng = core::Rng(out.trial.seed).stream("terrain");
  out.terrain = terrain::generate_terrain(terrain_spec, terrain_rng);
  out.robot = robot_model(robot_file);
  return out;
}

}  // namespace crawlbench::report
