#include "terrain/terrain_spec.hpp"

#include <cmath>
#include <filesystem>

#include "terrain/course.hpp"

namespace crawlbench::terrain {

using core::ConfigNode;
using core::Range;

namespace {

const std::vector<std::string> kTypes = {
    "flat",      "slope",          "step",     "stairs", "rubble",
    "stepfield", "crossing_ramps", "gap",      "rails",  "random_heightfield",
    "mesh",      "heightmap",      "composite"};
const std::vector<std::string> kDirections = {"up", "down"};

void read_width(const ConfigNode& node, double& width_m) {
  node.read("width_m", width_m, Range::positive());
}

bool read_direction(const ConfigNode& node) {
  std::string direction = "up";
  node.read_choice("direction", direction, kDirections);
  return direction == "up";
}

// A file path relative to the folder of the spec's file; reports a missing file at the key.
std::string read_file_key(const ConfigNode& node, std::string_view key) {
  std::string file;
  if (!node.require(key)) return file;
  node.read(key, file);
  if (file.empty()) {
    node.error_at(key, "must name a file");
    return file;
  }
  std::filesystem::path path(file);
  if (path.is_relative()) path = node.base_directory() / path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    node.error_at(key, "file '" + path.string() + "' does not exist");
  }
  return path.string();
}

FlatSpec read_flat(const ConfigNode& n) {
  FlatSpec s;
  n.read("length_m", s.length_m, Range::positive());
  read_width(n, s.width_m);
  return s;
}

SlopeSpec read_slope(const ConfigNode& n) {
  SlopeSpec s;
  n.read("distance_m", s.distance_m, Range::non_negative());
  n.read("length_m", s.length_m, Range::positive());
  n.read_degrees("inclination_deg", s.inclination_rad, Range::closed(-60, 60));
  n.read_degrees("cross_slope_deg", s.cross_slope_rad, Range::closed(-45, 45));
  n.read("transition_m", s.transition_m, Range::positive());
  read_width(n, s.width_m);
  return s;
}

StepSpec read_step(const ConfigNode& n) {
  StepSpec s;
  n.read("height_m", s.height_m, Range::positive());
  n.read("distance_m", s.distance_m, Range::positive());
  n.read_degrees("yaw_deg", s.yaw_rad, Range::closed(-75, 75));
  s.up = read_direction(n);
  n.read("length_m", s.length_m, Range::positive());
  read_width(n, s.width_m);
  return s;
}

StairsSpec read_stairs(const ConfigNode& n) {
  StairsSpec s;
  n.read("riser_m", s.riser_m, Range::positive());
  if (n.has("tread_m") && n.has("inclination_deg")) {
    n.error_at("inclination_deg", "give tread_m or inclination_deg, not both");
  }
  n.read("tread_m", s.tread_m, Range::positive());
  if (n.has("inclination_deg")) {
    double inclination = 0.0;
    n.read_degrees("inclination_deg", inclination, {0.0, 80.0, true, false});
    if (inclination > 0) s.tread_m = s.riser_m / std::tan(inclination);
  }
  n.read("count", s.count, Range::at_least(1));
  n.read("distance_m", s.distance_m, Range::positive());
  n.read("landing_m", s.landing_m, Range::positive());
  n.read("nosing_m", s.nosing_m, Range::non_negative());
  n.read("nosing_thickness_m", s.nosing_thickness_m, Range::positive());
  s.up = read_direction(n);
  read_width(n, s.width_m);
  if (s.nosing_m >= s.tread_m) n.error_at("nosing_m", "must be shorter than the tread");
  if (s.nosing_m > 0 && s.nosing_thickness_m >= s.riser_m) {
    n.error_at("nosing_thickness_m", "must be less than the riser");
  }
  return s;
}

RubbleSpec read_rubble(const ConfigNode& n) {
  RubbleSpec s;
  n.read("distance_m", s.distance_m, Range::non_negative());
  n.read("length_m", s.length_m, Range::positive());
  n.read("field_width_m", s.field_width_m, Range::positive());
  n.read("density", s.density, Range::left_open(0.0, 0.9));
  n.read("size_min_m", s.size_min_m, Range::positive());
  n.read("size_max_m", s.size_max_m, Range::positive());
  n.read("height_min_m", s.height_min_m, Range::positive());
  n.read("height_max_m", s.height_max_m, Range::positive());
  n.read_degrees("tilt_max_deg", s.tilt_max_rad, Range::closed(0, 60));
  n.read("box_weight", s.box_weight, Range::non_negative());
  n.read("slab_weight", s.slab_weight, Range::non_negative());
  n.read("prism_weight", s.prism_weight, Range::non_negative());
  n.read("pipe_weight", s.pipe_weight, Range::non_negative());
  n.read("material_density_kg_m3", s.material_density_kg_m3, Range::positive());
  n.read("loose_max_mass_kg", s.loose_max_mass_kg, Range::closed(0, 1000));
  n.read("max_pieces", s.max_pieces, Range::at_least(1));
  read_width(n, s.width_m);
  if (s.size_max_m < s.size_min_m) n.error_at("size_max_m", "must be >= size_min_m");
  if (s.height_max_m < s.height_min_m) n.error_at("height_max_m", "must be >= height_min_m");
  if (s.box_weight + s.slab_weight + s.prism_weight + s.pipe_weight <= 0) {
    n.error("at least one of box_weight, slab_weight, prism_weight, pipe_weight must be > 0");
  }
  if (s.field_width_m > s.width_m) n.error_at("field_width_m", "must be <= width_m");
  if (s.size_max_m >= std::min(s.length_m, s.field_width_m)) {
    n.error_at("size_max_m", "must be smaller than the field");
  }
  return s;
}

StepfieldSpec read_stepfield(const ConfigNode& n) {
  static const std::vector<std::string> kLayouts = {"flat", "hill", "diagonal_hill"};
  StepfieldSpec s;
  n.read("distance_m", s.distance_m, Range::non_negative());
  n.read("unit_m", s.unit_m, Range::positive());
  n.read("height_unit_m", s.height_unit_m, Range::positive());
  n.read("columns", s.columns, Range::at_least(1));
  n.read("rows", s.rows, Range::at_least(1));
  n.read("max_units", s.max_units, Range::at_least(1));
  std::string layout = "flat";
  n.read_choice("layout", layout, kLayouts);
  s.layout = layout == "hill"            ? StepfieldSpec::Layout::kHill
             : layout == "diagonal_hill" ? StepfieldSpec::Layout::kDiagonalHill
                                         : StepfieldSpec::Layout::kFlat;
  read_width(n, s.width_m);
  return s;
}

CrossingRampsSpec read_crossing_ramps(const ConfigNode& n) {
  CrossingRampsSpec s;
  s.angle_rad = core::deg_to_rad(15.0);
  n.read("distance_m", s.distance_m, Range::non_negative());
  n.read_degrees("angle_deg", s.angle_rad, {0.0, 45.0, true, false});
  n.read("cell_m", s.cell_m, Range::positive());
  n.read("columns", s.columns, Range::at_least(1));
  n.read("rows", s.rows, Range::at_least(1));
  read_width(n, s.width_m);
  return s;
}

GapSpec read_gap(const ConfigNode& n) {
  GapSpec s;
  n.read("distance_m", s.distance_m, Range::positive());
  n.read("gap_m", s.gap_m, Range::positive());
  n.read("depth_m", s.depth_m, Range::positive());
  n.read("far_length_m", s.far_length_m, Range::positive());
  read_width(n, s.width_m);
  return s;
}

RailsSpec read_rails(const ConfigNode& n) {
  RailsSpec s;
  s.angle_rad = core::kPi / 2;
  n.read("distance_m", s.distance_m, Range::positive());
  n.read("height_m", s.height_m, Range::positive());
  n.read("rail_width_m", s.rail_width_m, Range::positive());
  n.read_degrees("angle_deg", s.angle_rad, Range::closed(15, 90));
  n.read("count", s.count, Range::at_least(1));
  n.read("spacing_m", s.spacing_m, Range::positive());
  read_width(n, s.width_m);
  if (s.count > 1 && s.spacing_m <= s.rail_width_m / std::sin(s.angle_rad)) {
    n.error_at("spacing_m", "must leave room between the rails (more than their width)");
  }
  return s;
}

RandomHeightfieldSpec read_random_heightfield(const ConfigNode& n) {
  static const std::vector<std::string> kNoise = {"uniform", "smooth"};
  RandomHeightfieldSpec s;
  n.read("distance_m", s.distance_m, Range::non_negative());
  n.read("length_m", s.length_m, Range::positive());
  n.read("field_width_m", s.field_width_m, Range::positive());
  std::string noise = "smooth";
  n.read_choice("noise", noise, kNoise);
  s.noise = noise == "uniform" ? RandomHeightfieldSpec::Noise::kUniform
                               : RandomHeightfieldSpec::Noise::kSmooth;
  n.read("amplitude_m", s.amplitude_m, Range::positive());
  n.read("wavelength_m", s.wavelength_m, Range::positive());
  n.read("cell_m", s.cell_m, Range::positive());
  read_width(n, s.width_m);
  if (s.cell_m * 2 > std::min(s.length_m, s.field_width_m)) {
    n.error_at("cell_m", "must be at most half the field's length and width");
  }
  return s;
}

MeshSpec read_mesh(const ConfigNode& n) {
  static const std::vector<std::string> kUnits = {"m", "cm", "mm"};
  MeshSpec s;
  s.file = read_file_key(n, "file");
  std::string unit = "m";
  n.read_choice("unit", unit, kUnits);
  s.unit_scale = unit == "mm" ? 0.001 : unit == "cm" ? 0.01 : 1.0;
  n.read("scale", s.scale, Range::positive());
  std::vector<double> pose;
  n.read("pose", pose, Range::any(), 6);
  if (pose.size() == 6) {
    s.X_WM = core::make_pose(core::Vec3(pose[0], pose[1], pose[2]), core::deg_to_rad(pose[3]),
                             core::deg_to_rad(pose[4]), core::deg_to_rad(pose[5]));
  }
  n.read("ground", s.ground);
  read_width(n, s.width_m);
  return s;
}

HeightmapSpec read_heightmap(const ConfigNode& n) {
  HeightmapSpec s;
  s.file = read_file_key(n, "file");
  const std::string extension = std::filesystem::path(s.file).extension().string();
  if (!s.file.empty() && extension != ".png" && extension != ".csv" && extension != ".PNG" &&
      extension != ".CSV") {
    n.error_at("file", "must be a .png or a .csv file (got '" + s.file + "')");
  }
  n.read("cell_m", s.cell_m, Range::positive());
  n.read("height_scale_m", s.height_scale_m, Range::positive());
  n.read("offset_m", s.offset_m);
  n.read("distance_m", s.distance_m, Range::non_negative());
  read_width(n, s.width_m);
  return s;
}

// Reads one non-composite spec of a known type.
std::optional<PieceSpec> read_piece(const ConfigNode& n, const std::string& type) {
  if (type == "flat") return read_flat(n);
  if (type == "slope") return read_slope(n);
  if (type == "step") return read_step(n);
  if (type == "stairs") return read_stairs(n);
  if (type == "rubble") return read_rubble(n);
  if (type == "stepfield") return read_stepfield(n);
  if (type == "crossing_ramps") return read_crossing_ramps(n);
  if (type == "gap") return read_gap(n);
  if (type == "rails") return read_rails(n);
  if (type == "random_heightfield") return read_random_heightfield(n);
  if (type == "mesh") return read_mesh(n);
  if (type == "heightmap") return read_heightmap(n);
  return std::nullopt;
}

std::string read_type(const ConfigNode& n) {
  std::string type;
  if (!n.require("type")) return type;
  n.read_choice("type", type, kTypes);
  return type;
}

TerrainSpec to_terrain_spec(PieceSpec piece) {
  return std::visit([](auto&& s) -> TerrainSpec { return std::move(s); }, std::move(piece));
}

}  // namespace

TerrainSpec read_terrain_spec(const ConfigNode& node) {
  node.allow("kind");
  std::string description;
  node.read("description", description);
  const std::string type = read_type(node);
  if (type == "composite") {
    CompositeSpec composite;
    if (!node.require("pieces")) return composite;
    const auto elements = node.child("pieces").elements();
    if (node.child("pieces").is_sequence() && elements.empty()) {
      node.error_at("pieces", "must list at least one piece");
    }
    for (const ConfigNode& element : elements) {
      const std::string piece_type = read_type(element);
      element.read("description", description);
      if (piece_type == "composite") {
        element.error_at("type", "a composite piece cannot itself be a composite");
        continue;
      }
      if (auto piece = read_piece(element, piece_type)) composite.pieces.push_back(*piece);
    }
    return composite;
  }
  if (auto piece = read_piece(node, type)) return to_terrain_spec(std::move(*piece));
  return FlatSpec{};
}

std::string terrain_type_name(const TerrainSpec& spec) {
  static const char* kNames[] = {
      "flat",      "slope",          "step",     "stairs", "rubble",
      "stepfield", "crossing_ramps", "gap",      "rails",  "random_heightfield",
      "mesh",      "heightmap",      "composite"};
  return kNames[spec.index()];
}

TerrainMesh generate_terrain(const TerrainSpec& spec, core::Rng& rng) {
  return std::visit(
      [&](const auto& s) -> TerrainMesh {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, FlatSpec>) return generate_flat(s, rng);
        if constexpr (std::is_same_v<S, SlopeSpec>) return generate_slope(s, rng);
        if constexpr (std::is_same_v<S, StepSpec>) return generate_step(s, rng);
        if constexpr (std::is_same_v<S, StairsSpec>) return generate_stairs(s, rng);
        if constexpr (std::is_same_v<S, RubbleSpec>) return generate_rubble(s, rng);
        if constexpr (std::is_same_v<S, StepfieldSpec>) return generate_stepfield(s, rng);
        if constexpr (std::is_same_v<S, CrossingRampsSpec>) return generate_crossing_ramps(s, rng);
        if constexpr (std::is_same_v<S, GapSpec>) return generate_gap(s, rng);
        if constexpr (std::is_same_v<S, RailsSpec>) return generate_rails(s, rng);
        if constexpr (std::is_same_v<S, RandomHeightfieldSpec>) {
          return generate_random_heightfield(s, rng);
        }
        if constexpr (std::is_same_v<S, MeshSpec>) return generate_mesh(s, rng);
        if constexpr (std::is_same_v<S, HeightmapSpec>) return generate_heightmap(s, rng);
        if constexpr (std::is_same_v<S, CompositeSpec>) return generate_composite(s, rng);
      },
      spec);
}

core::Catalog catalog() {
  const std::string c = "terrain";
  return {
      {c, "flat", "level ground"},
      {c, "slope", "an inclined section: pitch along the path and/or a cross slope (roll)"},
      {c, "step", "a block to climb (up) or a drop (down); the edge may be oblique (yaw_deg)"},
      {c, "stairs", "a flight of stairs up or down: riser, tread or inclination, nosing"},
      {c, "rubble", "boxes, slabs, prisms and pipes stacked by dropping; optional loose pieces"},
      {c, "stepfield",
       "NIST symmetric stepfield: square posts, integer heights, flat/hill/"
       "diagonal_hill"},
      {c, "crossing_ramps",
       "NIST crossing ramps: a checkerboard of pitch and roll wedges (15 deg)"},
      {c, "gap", "a trench across the course"},
      {c, "rails", "bars lying across the path at an angle"},
      {c, "random_heightfield", "rough ground: uniform or smooth noise with amplitude, wavelength"},
      {c, "mesh", "an OBJ/STL/PLY/DAE file (assimp) with unit, scale and pose"},
      {c, "heightmap", "a grid of heights from a 16-bit PNG or a CSV file (a DEM)"},
      {c, "composite", "several pieces one after another along the path (a course)"},
  };
}

}  // namespace crawlbench::terrain
