#include "terrain/course.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/text.hpp"
#include "terrain/mesh_builder.hpp"

namespace crawlbench::terrain {

using core::Vec3;

TerrainMesh assemble_course(const std::vector<Piece>& pieces, std::string description) {
  if (pieces.empty()) throw std::logic_error("assemble_course: no pieces");
  // Levels in the course frame (entry level 0), then shifted so the lowest is z = 0.
  std::vector<double> start_x(pieces.size());
  std::vector<double> start_level(pieces.size());
  double x = 0.0;
  double level = 0.0;
  double lowest = 0.0;
  double half_width = 0.0;
  double x_min = 0.0;
  bool ground = false;
  for (size_t i = 0; i < pieces.size(); ++i) {
    start_x[i] = x;
    start_level[i] = level;
    lowest = std::min({lowest, level + pieces[i].base_level_m, level + pieces[i].exit_level_m});
    half_width = std::max(half_width, pieces[i].half_width_m);
    x_min = std::min(x_min, x + pieces[i].x_min_m);
    ground = ground || pieces[i].needs_ground;
    x += pieces[i].length_m;
    level += pieces[i].exit_level_m;
  }
  const double end_x = x;
  const double shift = -lowest;

  TerrainMesh out;
  out.description = std::move(description);
  out.course_length_m = end_x;
  out.course_half_width_m = half_width;
  const double support_bottom = -kEmbedDepth;
  const auto support = [&](double x0, double x1, double top) {
    if (top > 1e-9 && x1 > x0) {
      add_box(out, Vec3(x0, -half_width, support_bottom), Vec3(x1, half_width, top));
    }
  };
  if (ground) {
    support(-kApproachLength, 0.0, shift);
    support(end_x, end_x + kExitLength, shift + level);
  }
  for (size_t i = 0; i < pieces.size(); ++i) {
    const Piece& piece = pieces[i];
    const double z = shift + start_level[i];
    if (piece.needs_ground)
      support(start_x[i], start_x[i] + piece.length_m, z + piece.base_level_m);
    core::Pose X_WP = core::Pose::Identity();
    X_WP.translation() = Vec3(start_x[i], 0.0, z);
    append_mesh(out, piece.mesh, X_WP);
    for (LoosePiece loose : piece.mesh.loose_pieces) {
      loose.X_WP = X_WP * loose.X_WP;
      out.loose_pieces.push_back(std::move(loose));
    }
  }
  if (ground) {
    const double x0 = std::min(-kApproachLength, x_min) - kGroundMargin;
    const double x1 = end_x + kExitLength + kGroundMargin;
    const double y = half_width + kGroundMargin;
    add_box(out, Vec3(x0, -y, -kGroundThickness), Vec3(x1, y, 0.0));
  }
  return out;
}

Piece make_piece(const PieceSpec& spec, core::Rng& rng) {
  return std::visit(
      [&](const auto& s) -> Piece {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, FlatSpec>) return make_flat_piece(s);
        if constexpr (std::is_same_v<S, SlopeSpec>) return make_slope_piece(s);
        if constexpr (std::is_same_v<S, StepSpec>) return make_step_piece(s);
        if constexpr (std::is_same_v<S, StairsSpec>) return make_stairs_piece(s);
        if constexpr (std::is_same_v<S, RubbleSpec>) return make_rubble_piece(s, rng);
        if constexpr (std::is_same_v<S, StepfieldSpec>) return make_stepfield_piece(s, rng);
        if constexpr (std::is_same_v<S, CrossingRampsSpec>) return make_crossing_ramps_piece(s);
        if constexpr (std::is_same_v<S, GapSpec>) return make_gap_piece(s);
        if constexpr (std::is_same_v<S, RailsSpec>) return make_rails_piece(s);
        if constexpr (std::is_same_v<S, RandomHeightfieldSpec>) {
          return make_random_heightfield_piece(s, rng);
        }
        if constexpr (std::is_same_v<S, MeshSpec>) return make_mesh_piece(s);
        if constexpr (std::is_same_v<S, HeightmapSpec>) return make_heightmap_piece(s);
      },
      spec);
}

TerrainMesh generate_composite(const CompositeSpec& spec, core::Rng& rng) {
  if (spec.pieces.empty()) throw core::InputError("composite terrain: 'pieces' is empty");
  std::vector<Piece> pieces;
  std::vector<std::string> parts;
  for (size_t i = 0; i < spec.pieces.size(); ++i) {
    // One stream per piece, so adding a piece does not change the ones before it.
    core::Rng piece_rng = rng.stream("piece" + std::to_string(i));
    pieces.push_back(make_piece(spec.pieces[i], piece_rng));
    parts.push_back(pieces.back().mesh.description);
  }
  const std::string description = "composite: " + core::join(parts, " + ");
  return assemble_course(pieces, description);
}

}  // namespace crawlbench::terrain
