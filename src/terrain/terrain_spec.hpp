#pragma once
/// Terrain specs: one plain config struct per terrain type (member initialisers are the
/// defaults; every field gives its unit and valid range), chosen with std::variant, one reader
/// for all of them and one generator per type.
///
/// Conventions shared by every type (frame W): the robot starts at the origin facing +x; the
/// course runs along +x from x = 0 and its features lie in |y| <= width_m / 2; the surface
/// before the course (x < 0) is at the entry level, flat ground at the exit level follows the
/// course for at least 3 m, and a ground plane at z = 0 (the lowest level of the course)
/// extends at least 3 m beyond all of it. Levels: a course that goes down (step down, stairs
/// down, a gap) is raised so that its lowest level is z = 0, and the start is then higher.
/// Parameters are concrete numbers: batch samples any distribution before reading.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/catalog.hpp"
#include "core/config_reader.hpp"
#include "core/rng.hpp"
#include "terrain/terrain_mesh.hpp"

namespace crawlbench::terrain {

/// Level ground.
struct FlatSpec {
  double length_m = 10.0;  ///< course length along +x, m, > 0
  double width_m = 4.0;    ///< course width across y, m, > 0
};

/// An inclined section: pitch along +x (uphill for inclination > 0) and/or a cross slope that
/// tilts the robot in roll (the surface rises towards +y for cross_slope > 0, so roll > 0).
struct SlopeSpec {
  double distance_m = 1.0;       ///< flat approach from the start to the slope, m, >= 0
  double length_m = 3.0;         ///< horizontal length of the inclined section, m, > 0
  double inclination_rad = 0.0;  ///< key inclination_deg, pitch slope, in [-60, 60] deg
  double cross_slope_rad = 0.0;  ///< key cross_slope_deg, roll slope, in [-45, 45] deg
  /// length over which a cross slope blends in before and out after the section, m, > 0
  double transition_m = 0.5;
  double width_m = 4.0;  ///< course width, m, > 0
};

/// A step: a block (up) or a drop (down) whose edge may be oblique to the approach.
struct StepSpec {
  double height_m = 0.20;   ///< step height, m, > 0
  double distance_m = 1.5;  ///< start to the edge along x at y = 0, m, > 0
  double yaw_rad = 0.0;     ///< key yaw_deg, turn of the edge about +z, in [-75, 75] deg;
                            ///< < 0 turns it clockwise so the robot's right side meets it first
  bool up = true;           ///< key direction: up (a block) or down (a drop)
  double length_m = 2.0;    ///< up: block depth across the edge, m, > 0 (the whole robot
                            ///< must fit on it to drive off its far side)
  double width_m = 4.0;     ///< course width, m, > 0
};

/// A flight of stairs, up or down.
struct StairsSpec {
  double riser_m = 0.20;    ///< rise of each step, m, > 0
  double tread_m = 0.30;    ///< run of each step, m, > 0; or key inclination_deg in (0, 80):
                            ///< tread = riser / tan(inclination)
  int count = 5;            ///< number of risers, >= 1
  double distance_m = 1.5;  ///< start to the first riser, m, > 0
  double landing_m = 1.5;   ///< flat after the last riser (the top landing going up), m, > 0
  double nosing_m = 0.0;    ///< overhang of each tread over the riser below, m, in [0, tread)
  double nosing_thickness_m = 0.03;  ///< thickness of the overhang, m, in (0, riser)
  bool up = true;                    ///< key direction: up or down
  double width_m = 4.0;              ///< course width, m, > 0
};

/// Debris of a disaster site: boxes, slabs, prisms and pipes with random sizes and yaw, laid
/// out as they could lie: each piece is turned on to one of its faces on which it can stand and
/// dropped straight down; on the ground it lies flat on that face, on earlier pieces it settles
/// (tilts, at most tilt_max) into a stable resting pose: lying on a face or wedged on several
/// supports, its centre of mass over the hull of its contacts. Draws that find no such pose are
/// drawn again. Light pieces are loose rigid bodies, heavy ones static; no static piece rests on
/// a loose one.
struct RubbleSpec {
  double distance_m = 1.0;     ///< start to the rubble field, m, >= 0
  double length_m = 4.0;       ///< field length along x, m, > 0
  double field_width_m = 3.0;  ///< field width across y, m, in (0, width]
  double density = 0.3;        ///< fraction of the field area covered seen from above, (0, 0.9]
  double size_min_m = 0.10;    ///< smallest footprint edge, m, > 0
  double size_max_m = 0.40;    ///< largest footprint edge, m, >= size_min, < field length/width
  double height_min_m = 0.03;  ///< smallest thickness (pipe diameter), m, > 0
  double height_max_m = 0.15;  ///< largest thickness, m, >= height_min; a piece is laid on a
                               ///< face it is at most this thick across (or its own thickness)
  /// key tilt_max_deg, the largest tilt (angle of its bottom face to the horizontal) at which a
  /// piece may rest on earlier pieces, in [0, 60] deg; pieces on the ground lie flat
  double tilt_max_rad = 0.35;
  double box_weight = 1.0;    ///< relative frequency of boxes, >= 0
  double slab_weight = 1.0;   ///< of slabs (thin and wide), >= 0
  double prism_weight = 1.0;  ///< of triangular prisms, >= 0 (the weights must not all be 0)
  double pipe_weight = 1.0;   ///< of pipes (12-sided cylinders lying down), >= 0
  /// mass density of every piece (mass = density x volume), kg/m^3, > 0: concrete ~2400,
  /// brick ~1900, wood ~600
  double material_density_kg_m3 = 2400.0;
  /// pieces of at most this mass are loose (rigid bodies the simulation moves), heavier ones
  /// static (part of the terrain mesh), kg, in [0, 1000]; 0: every piece static. Why 10 kg: the
  /// robot (47 kg, belt mu ~0.8) pushes with up to ~370 N, and a 10 kg concrete piece on rubble
  /// (mu ~0.8) slides at ~80 N, so such a piece is pushed aside rather than climbed; heavier
  /// pieces behave as part of the pile
  double loose_max_mass_kg = 10.0;
  int max_pieces = 5000;  ///< safety cap on the number of pieces, >= 1 (draws: 20 x this)
  double width_m = 4.0;   ///< course width, m, > 0
};

/// NIST-style symmetric stepfield: square posts of one unit width with integer unit heights.
struct StepfieldSpec {
  enum class Layout { kFlat, kHill, kDiagonalHill };
  double distance_m = 1.0;        ///< start to the field, m, >= 0
  double unit_m = 0.15;           ///< post width, m, > 0
  double height_unit_m = 0.10;    ///< height of one unit, m, > 0
  int columns = 10;               ///< posts along x, >= 1
  int rows = 10;                  ///< posts across y, >= 1
  int max_units = 3;              ///< tallest post in units, >= 1 (every post is >= 1 unit)
  Layout layout = Layout::kFlat;  ///< key layout: flat (random, mirror-symmetric), hill
                                  ///< (pyramid), diagonal_hill (ridge along the diagonal)
  double width_m = 4.0;           ///< course width, m, > 0 (at least rows * unit)
};

/// NIST crossing ramps: a checkerboard of wedges alternating pitch and roll ramps.
struct CrossingRampsSpec {
  double distance_m = 1.0;    ///< start to the ramps, m, >= 0
  double angle_rad = 0.2618;  ///< key angle_deg, ramp inclination, in (0, 45] deg; 15 default
  double cell_m = 0.6;        ///< side of one square ramp, m, > 0
  int columns = 6;            ///< ramps along x, >= 1
  int rows = 4;               ///< ramps across y, >= 1
  double width_m = 4.0;       ///< course width, m, > 0 (at least rows * cell)
};

/// A trench across the course.
struct GapSpec {
  double distance_m = 1.5;    ///< start to the near edge, m, > 0
  double gap_m = 0.30;        ///< trench width along x, m, > 0
  double depth_m = 0.50;      ///< trench depth, m, > 0
  double far_length_m = 2.0;  ///< platform after the trench, m, > 0
  double width_m = 4.0;       ///< course width, m, > 0
};

/// Rails (bars of square-ish section) lying across the path.
struct RailsSpec {
  double distance_m = 1.5;     ///< start to the first rail centre along x at y = 0, m, > 0
  double height_m = 0.10;      ///< rail height, m, > 0
  double rail_width_m = 0.08;  ///< rail width across its own length, m, > 0
  double angle_rad = 1.5708;   ///< key angle_deg, angle between rail and path, in [15, 90] deg
  int count = 3;               ///< number of rails, >= 1
  double spacing_m = 1.0;      ///< between rail centres along x, m, > rail width
  double width_m = 4.0;        ///< course width, m, > 0
};

/// Random rough ground: a heightfield in [0, amplitude], zero at its border.
struct RandomHeightfieldSpec {
  enum class Noise { kUniform, kSmooth };
  double distance_m = 1.0;       ///< start to the field, m, >= 0
  double length_m = 4.0;         ///< field length along x, m, > 0
  double field_width_m = 3.0;    ///< field width across y, m, in (0, width]
  Noise noise = Noise::kSmooth;  ///< key noise: uniform (independent per vertex) or smooth
  double amplitude_m = 0.10;     ///< largest height, m, > 0
  double wavelength_m = 0.5;     ///< smooth: spacing of the random lattice, m, > 0
  double cell_m = 0.05;          ///< grid spacing, m, > 0
  double width_m = 4.0;          ///< course width, m, > 0
};

/// A mesh file (OBJ/STL/PLY/DAE, anything assimp reads) placed in the course. Coordinates are
/// taken as the file has them (z up; a DAE's up_axis is ignored): rotate a y-up file with pose.
struct MeshSpec {
  std::string file;         ///< path (relative paths are resolved against the spec's folder)
  double unit_scale = 1.0;  ///< key unit: m (1), cm (0.01) or mm (0.001)
  double scale = 1.0;       ///< extra uniform scale, > 0
  core::Pose X_WM = core::Pose::Identity();  ///< key pose: [x, y, z (m), roll, pitch, yaw (deg)]
  bool ground = true;                        ///< add the ground plane around it
  double width_m = 4.0;                      ///< course width, m, > 0
};

/// A grid of heights (a digital elevation model): a 16-bit (or 8-bit) grey PNG or a CSV file.
/// Sample (column c, row r) lies at x = distance + c * cell, rows centred on y = 0 with row 0
/// (the top of the image, the first CSV row) at +y; the grid's triangles join the samples.
struct HeightmapSpec {
  std::string file;      ///< .png or .csv (rows of numbers); relative to the spec's folder
  double cell_m = 0.05;  ///< grid spacing, m, > 0
  /// PNG: the height of full white (65535 or 255), m; CSV: metres per value. > 0
  double height_scale_m = 1.0;
  double offset_m = 0.0;    ///< added to every height, m
  double distance_m = 1.0;  ///< start to the first column, m, >= 0
  double width_m = 4.0;     ///< course width, m, > 0
};

/// One piece of a composite course: any type but composite.
using PieceSpec = std::variant<FlatSpec, SlopeSpec, StepSpec, StairsSpec, RubbleSpec, StepfieldSpec,
                               CrossingRampsSpec, GapSpec, RailsSpec, RandomHeightfieldSpec,
                               MeshSpec, HeightmapSpec>;

/// Several pieces one after another along +x; each starts at the level where the last ended.
struct CompositeSpec {
  std::vector<PieceSpec> pieces;  ///< at least one
};

/// Any terrain; the YAML key `type` chooses the alternative.
using TerrainSpec = std::variant<FlatSpec, SlopeSpec, StepSpec, StairsSpec, RubbleSpec,
                                 StepfieldSpec, CrossingRampsSpec, GapSpec, RailsSpec,
                                 RandomHeightfieldSpec, MeshSpec, HeightmapSpec, CompositeSpec>;

/// Reads a spec; `type` chooses the alternative. Accepts (and ignores) a top-level `kind` key
/// so library files (`kind: terrain`) read directly. Problems go to the node's document.
TerrainSpec read_terrain_spec(const core::ConfigNode& node);

/// The name of a spec's type as YAML spells it ("stairs").
std::string terrain_type_name(const TerrainSpec& spec);

TerrainMesh generate_flat(const FlatSpec& spec, core::Rng& rng);
TerrainMesh generate_slope(const SlopeSpec& spec, core::Rng& rng);
TerrainMesh generate_step(const StepSpec& spec, core::Rng& rng);
TerrainMesh generate_stairs(const StairsSpec& spec, core::Rng& rng);
TerrainMesh generate_rubble(const RubbleSpec& spec, core::Rng& rng);
TerrainMesh generate_stepfield(const StepfieldSpec& spec, core::Rng& rng);
TerrainMesh generate_crossing_ramps(const CrossingRampsSpec& spec, core::Rng& rng);
TerrainMesh generate_gap(const GapSpec& spec, core::Rng& rng);
TerrainMesh generate_rails(const RailsSpec& spec, core::Rng& rng);
TerrainMesh generate_random_heightfield(const RandomHeightfieldSpec& spec, core::Rng& rng);
/// Throws core::FileError naming the file when it is missing, empty or unreadable.
TerrainMesh generate_mesh(const MeshSpec& spec, core::Rng& rng);
/// Throws core::FileError naming the file when it is missing, empty or unreadable.
TerrainMesh generate_heightmap(const HeightmapSpec& spec, core::Rng& rng);
TerrainMesh generate_composite(const CompositeSpec& spec, core::Rng& rng);

/// Dispatches to the generator of the spec's type.
TerrainMesh generate_terrain(const TerrainSpec& spec, core::Rng& rng);

/// The terrain types, for `crawlbench list`.
core::Catalog catalog();

}  // namespace crawlbench::terrain
