#pragma once
/// A course is built from pieces, each in its own frame P (x along the path from the piece's
/// start, entry level z = 0), and assembled in W: pieces one after another along +x, each
/// raised to the level where the previous one ended, support blocks under raised sections, flat
/// approach and exit regions and one ground plane at z = 0 under everything.

#include <vector>

#include "core/rng.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::terrain {

/// How far the solids of a piece reach below its lowest level into what supports it (m), so
/// that no solid has a zero-height wall and no face lies exactly on the face below.
inline constexpr double kEmbedDepth = 0.05;
/// Flat ground before the course and after it, m.
inline constexpr double kApproachLength = 3.0;
inline constexpr double kExitLength = 3.0;
/// How far the ground plane extends beyond the approach, the exit and the sides, m.
inline constexpr double kGroundMargin = 3.0;
inline constexpr double kGroundThickness = 1.0;

/// One piece of a course in its frame P: closed solids resting on base_level_m (and reaching
/// kEmbedDepth below it), features within x in [x_min_m, length_m], |y| <= half_width_m.
struct Piece {
  TerrainMesh mesh;           ///< solids in P; loose_pieces are in P too
  double length_m = 0.0;      ///< x where the piece ends (the next piece starts), m
  double x_min_m = 0.0;       ///< smallest x of the features (may be < 0), m
  double half_width_m = 2.0;  ///< half the course width, m
  double exit_level_m = 0.0;  ///< level of the surface after the piece, relative to entry, m
  double base_level_m = 0.0;  ///< lowest level the piece rests on, <= min(0, exit_level_m)
  bool needs_ground = true;   ///< false: no ground plane (a mesh that brings its own)
};

Piece make_flat_piece(const FlatSpec& spec);
Piece make_slope_piece(const SlopeSpec& spec);
Piece make_step_piece(const StepSpec& spec);
Piece make_stairs_piece(const StairsSpec& spec);
/// What the rubble generator did: pieces by how they came to rest, and draws rejected.
struct RubbleStats {
  int pieces = 0;             ///< placed
  int loose = 0;              ///< of them loose
  int flat_on_ground = 0;     ///< lying on a face on the ground
  int on_one_piece = 0;       ///< settled on one earlier piece alone
  int wedged = 0;             ///< settled on several supports (pieces, the ground)
  int attempts = 0;           ///< draws
  int rejected_unstable = 0;  ///< no stable pose found
  int rejected_on_loose = 0;  ///< a static piece that landed on a loose one
  int rejected_outside = 0;   ///< not inside the field
  int settled = 0;            ///< draws that landed on earlier pieces and were settled
  long drops = 0;             ///< drops computed (settling tries one per tilt)
};
Piece make_rubble_piece(const RubbleSpec& spec, core::Rng& rng, RubbleStats* stats = nullptr);
Piece make_stepfield_piece(const StepfieldSpec& spec, core::Rng& rng);
Piece make_crossing_ramps_piece(const CrossingRampsSpec& spec);
Piece make_gap_piece(const GapSpec& spec);
Piece make_rails_piece(const RailsSpec& spec);
Piece make_random_heightfield_piece(const RandomHeightfieldSpec& spec, core::Rng& rng);
Piece make_mesh_piece(const MeshSpec& spec);
Piece make_heightmap_piece(const HeightmapSpec& spec);
Piece make_piece(const PieceSpec& spec, core::Rng& rng);

/// Places the pieces one after another along +x and adds supports and the ground plane.
TerrainMesh assemble_course(const std::vector<Piece>& pieces, std::string description);

}  // namespace crawlbench::terrain
