#include "analysis/failures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "core/frames.hpp"
#include "core/robot_part.hpp"

namespace crawlbench::analysis {

namespace {

using nlohmann::json;

std::optional<double> number_at(const json& object, const char* key) {
  if (!object.is_object() || !object.contains(key) || !object[key].is_number()) {
    return std::nullopt;
  }
  return object[key].get<double>();
}

std::string tilt_of(const json& end) {
  const auto roll = number_at(end, "roll_rad");
  const auto pitch = number_at(end, "pitch_rad");
  if (!roll || !pitch) return "?";
  const double level = kLevelTilt_deg * core::kPi / 180.0;
  if (std::fabs(*roll) < level && std::fabs(*pitch) < level) return "level";
  // Rz·Ry·Rx about R's axes (x forward, y left): pitch < 0 lifts the nose, roll > 0 the left.
  if (std::fabs(*pitch) >= std::fabs(*roll)) return *pitch < 0 ? "backwards" : "forwards";
  return *roll > 0 ? "onto its right" : "onto its left";
}

// The group of parts a recent contact's part name belongs to, as resting_on() names them.
std::string part_group(const std::string& part) {
  if (part == "hull" || part == "sensor") return "chassis";
  if (part.rfind("flipper_side", 0) == 0) return "flipper side plates";
  if (part == "main_belt" || part.rfind("flipper_belt", 0) == 0) return "belts only";
  return "";
}

std::string resting_on(const json& end) {
  if (!end.is_object() || !end.contains("recent_contacts") || !end["recent_contacts"].is_array()) {
    return "?";
  }
  std::set<std::string> groups;
  for (const json& part : end["recent_contacts"]) {
    if (part.is_string()) groups.insert(part_group(part.get<std::string>()));
  }
  for (const char* group : {"chassis", "flipper side plates", "belts only"}) {
    if (groups.count(group)) return group;
  }
  return "nothing";
}

// What of the terrain the parts resting_on() names touched, the most particular feature first: a
// loose piece, a rubble piece, an edge, else faces only.
std::string terrain_under(const json& end, const std::string& resting) {
  if (resting == "?" || resting == "nothing") return resting;
  if (!end.is_object() || !end.contains("recent_terrain") || !end["recent_terrain"].is_object()) {
    return "?";
  }
  std::set<std::string> touched;
  for (const auto& [part, features] : end["recent_terrain"].items()) {
    if (part_group(part) != resting || !features.is_array()) continue;
    for (const json& f : features) {
      if (f.is_string()) touched.insert(f.get<std::string>());
    }
  }
  using core::TerrainFeature;
  const std::pair<TerrainFeature, const char*> kMostParticularFirst[] = {
      {TerrainFeature::kLoosePiece, "loose piece"},
      {TerrainFeature::kPiece, "rubble piece"},
      {TerrainFeature::kEdge, "edge"},
      {TerrainFeature::kFace, "faces"}};
  for (const auto& [feature, name] : kMostParticularFirst) {
    if (touched.count(core::to_string(feature))) return name;
  }
  return "?";
}

std::string flippers_short(const json& end) {
  if (!end.is_object() || !end.contains("flipper_angle_rad") ||
      !end.contains("flipper_target_rad")) {
    return "?";
  }
  std::array<bool, 4> short_of{};  // LF, LB, RF, RB
  const double lag = kLagDeg * core::kPi / 180.0;
  for (size_t i = 0; i < 4; ++i) {
    const auto angle = number_at(end["flipper_angle_rad"], core::kFlipperNames[i]);
    const auto target = number_at(end["flipper_target_rad"], core::kFlipperNames[i]);
    short_of[i] = angle && target && std::fabs(*target - *angle) > lag;
  }
  const auto are = [&](bool lf, bool lb, bool rf, bool rb) {
    return short_of == std::array<bool, 4>{lf, lb, rf, rb};
  };
  if (are(false, false, false, false)) return "none";
  if (are(true, true, true, true)) return "all";
  if (are(true, false, true, false)) return "front";
  if (are(false, true, false, true)) return "rear";
  if (are(true, true, false, false)) return "left";
  if (are(false, false, true, true)) return "right";
  std::string names;
  for (size_t i = 0; i < 4; ++i) {
    if (!short_of[i]) continue;
    if (!names.empty()) names += "+";
    names += core::kFlipperNames[i];
  }
  return names;
}

std::string error_kind(const std::string& message) {
  const size_t cut = message.find_first_of("0123456789:(");
  std::string kind = message.substr(0, cut);
  while (!kind.empty() && (kind.back() == ' ' || kind.back() == '=')) kind.pop_back();
  return kind.empty() ? "error" : kind;
}

std::string phrase_terrain(const std::string& value) {
  if (value == "loose piece") return "on a loose piece";
  if (value == "rubble piece") return "on a rubble piece";
  if (value == "edge") return "at an edge";
  if (value == "faces") return "away from edges and pieces";
  return value;
}

std::string outcome_words(const std::string& outcome) {
  if (outcome == "tipped_over") return "tipped over";
  if (outcome == "stuck") return "stuck";
  if (outcome == "timeout") return "out of time";
  if (outcome == "out_of_bounds") return "left the course";
  return outcome;
}

}  // namespace

std::string FailureSignature::description() const {
  const std::string who = controller.empty() ? "" : controller + ": ";
  if (outcome == "error") return who + "error: " + error_kind;
  std::string text = who + outcome_words(outcome);
  if (tilt != "?") {
    if (tilt == "level") {
      text += outcome == "tipped_over" ? "" : ", level";
    } else {
      text += (outcome == "tipped_over" ? " " : ", tilted ") + tilt;
    }
  }
  // A controller without modes (the baselines) reports "none": nothing to say.
  if (!mode.empty() && mode != "none") text += ", in " + mode + " mode";
  if (resting_on == "chassis") text += ", the chassis touching";
  if (resting_on == "flipper side plates") text += ", flipper side plates touching";
  if (resting_on == "nothing") text += ", nothing touching";
  if (!terrain.empty() && terrain != "?" && terrain != "nothing") {
    const bool after_part = resting_on == "chassis" || resting_on == "flipper side plates";
    text += (after_part ? " " : ", ") + phrase_terrain(terrain);
  }
  if (flippers_short != "none" && flippers_short != "?") {
    text += flippers_short == "all" ? ", all flippers" : ", " + flippers_short + " flipper(s)";
    text += " short of their targets";
  }
  return text;
}

json FailureSignature::to_json() const {
  json j = {{"outcome", outcome}, {"tilt", tilt}, {"resting_on", resting_on},
            {"terrain", terrain}, {"mode", mode}, {"flippers_short", flippers_short}};
  if (outcome == "error") j["error_kind"] = error_kind;
  if (!controller.empty()) j["controller"] = controller;
  return j;
}

std::optional<FailureSignature> failure_signature(const json& record) {
  const std::string outcome = record.value("outcome", "");
  if (outcome == "success") return std::nullopt;
  FailureSignature s;
  s.outcome = outcome.empty() ? "?" : outcome;
  if (record.contains("parameters") && record["parameters"].is_object() &&
      record["parameters"].contains("controller") &&
      record["parameters"]["controller"].is_string()) {
    s.controller = record["parameters"]["controller"].get<std::string>();
  }
  if (s.outcome == "error") {
    s.error_kind = error_kind(record.value("message", ""));
    return s;
  }
  const json* end = nullptr;
  if (record.contains("metrics") && record["metrics"].is_object() &&
      record["metrics"].contains("end")) {
    end = &record["metrics"]["end"];
  }
  static const json kNone;
  const json& e = end ? *end : kNone;
  s.tilt = tilt_of(e);
  s.resting_on = resting_on(e);
  s.terrain = terrain_under(e, s.resting_on);
  s.mode = e.is_object() && e.contains("mode") && e["mode"].is_string()
               ? e["mode"].get<std::string>()
               : "";
  s.flippers_short = flippers_short(e);
  return s;
}

namespace {

std::string phrase_resting_on(const std::string& value) {
  if (value == "chassis") return "the chassis touching";
  if (value == "flipper side plates") return "flipper side plates touching";
  if (value == "nothing") return "nothing touching";
  return value == "belts only" ? "only belts touching" : value;
}

std::string phrase_touching_terrain(const std::string& value) {
  return "touching " + (value == "faces" ? std::string("only faces, away from edges and pieces")
                                         : (value == "edge" ? "an edge" : "a " + value));
}

std::string phrase_flippers_short(const std::string& value) {
  if (value == "none") return "every flipper at its target";
  if (value == "all") return "all flippers short of their targets";
  return value + " flipper(s) short of their targets";
}

// The most common value when it holds for at least kDetailShare of the members.
std::optional<std::pair<std::string, size_t>> majority(const std::map<std::string, size_t>& counts,
                                                       size_t members) {
  std::optional<std::pair<std::string, size_t>> best;
  for (const auto& [value, n] : counts) {
    if (value != "?" && (!best || n > best->second)) best = std::make_pair(value, n);
  }
  if (best && static_cast<double>(best->second) >= kDetailShare * static_cast<double>(members)) {
    return best;
  }
  return std::nullopt;
}

}  // namespace

std::string FailureCluster::mechanism() const {
  FailureSignature primary = signature;
  // Strings, not literals: in the unity build GCC 12 inlines operator=(const char*) into a copy
  // it then takes for an overlapping one (-Wrestrict, GCC bug 105651), an error under -Werror.
  primary.resting_on = std::string("?");
  primary.terrain = std::string("?");
  primary.flippers_short = std::string("none");
  return primary.description();
}

std::string FailureCluster::description() const {
  std::string text = mechanism();
  if (signature.outcome == "error") return text;
  const size_t n = members.size();
  const auto detail = [&](const std::map<std::string, size_t>& counts, auto phrase) {
    if (const auto m = majority(counts, n)) {
      text +=
          "; " + phrase(m->first) + " in " + std::to_string(m->second) + " of " + std::to_string(n);
    }
  };
  detail(resting_on, phrase_resting_on);
  detail(terrain, phrase_touching_terrain);
  detail(flippers_short, phrase_flippers_short);
  return text;
}

std::vector<FailureCluster> cluster_failures(const std::vector<const json*>& records) {
  std::map<FailureSignature, FailureCluster> by_signature;
  for (const json* r : records) {
    const std::optional<FailureSignature> s = failure_signature(*r);
    if (!s) continue;
    FailureSignature primary = *s;
    primary.resting_on.clear();
    primary.terrain.clear();
    primary.flippers_short.clear();
    FailureCluster& c = by_signature[primary];
    c.signature = primary;
    c.members.push_back(r);
    if (s->outcome != "error") {
      ++c.resting_on[s->resting_on];
      ++c.terrain[s->terrain];
      ++c.flippers_short[s->flippers_short];
    }
  }
  std::vector<FailureCluster> clusters;
  for (auto& [signature, cluster] : by_signature) {
    const auto most = [&](const std::map<std::string, size_t>& counts) {
      std::pair<std::string, size_t> best{"", 0};
      for (const auto& [value, n] : counts) {
        if (n > best.second) best = {value, n};
      }
      return best.first;
    };
    cluster.signature.resting_on = most(cluster.resting_on);
    cluster.signature.terrain = most(cluster.terrain);
    cluster.signature.flippers_short = most(cluster.flippers_short);
    std::vector<std::pair<double, size_t>> xs;
    for (size_t i = 0; i < cluster.members.size(); ++i) {
      const json& m = *cluster.members[i];
      const json& metrics = m.contains("metrics") ? m["metrics"] : json();
      const auto x = metrics.is_object() && metrics.contains("end")
                         ? number_at(metrics["end"], "x_m")
                         : std::nullopt;
      xs.emplace_back(x.value_or(0.0), i);
    }
    std::stable_sort(xs.begin(), xs.end());
    cluster.representative = cluster.members[xs[(xs.size() - 1) / 2].second];
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const auto& a, const auto& b) {
    return a.members.size() > b.members.size();
  });
  return clusters;
}

json failure_clusters_json(const std::vector<FailureCluster>& clusters) {
  size_t failures = 0;
  for (const FailureCluster& c : clusters) failures += c.members.size();
  json out = json::array();
  for (const FailureCluster& c : clusters) {
    json ids = json::array();
    std::optional<double> x_min, x_max;
    for (const json* m : c.members) {
      ids.push_back(m->value("trial_id", ""));
      if (m->contains("metrics") && (*m)["metrics"].is_object() &&
          (*m)["metrics"].contains("end")) {
        if (const auto x = number_at((*m)["metrics"]["end"], "x_m")) {
          x_min = std::min(x_min.value_or(*x), *x);
          x_max = std::max(x_max.value_or(*x), *x);
        }
      }
    }
    out.push_back(
        {{"mechanism", c.mechanism()},
         {"description", c.description()},
         {"signature", c.signature.to_json()},
         {"trials", c.members.size()},
         {"share", failures ? static_cast<double>(c.members.size()) / failures : 0.0},
         {"trial_ids", ids},
         {"representative", c.representative->value("trial_id", "")},
         {"end_x_m",
          {{"min", x_min ? json(*x_min) : json()}, {"max", x_max ? json(*x_max) : json()}}},
         {"resting_on", c.resting_on},
         {"terrain", c.terrain},
         {"flippers_short", c.flippers_short}});
  }
  return out;
}

}  // namespace crawlbench::analysis
