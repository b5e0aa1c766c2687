#pragma once
/// Randomised and swept parameters at the YAML level.
///
/// Any numeric parameter of a scenario (terrain, start pose, robot mass, friction, sensor
/// noise, controller parameters, ...) may be written as a distribution instead of a number:
///   {uniform: [a, b]}                  a <= b, drawn in [a, b)
///   {normal: [mu, sigma], clip: [a, b]} sigma >= 0; clip (optional) clamps the draw to [a, b]
///   {int: [a, b]}                      an integer in [a, b], both inclusive
///   {choice: [v1, v2, ...]}            one of the values (any YAML), equally likely
///   {grid: [v1, v2, ...]}              a sweep: every value in turn (Cartesian product of all
///                                      grids of a scenario), not a random draw
/// Resolution replaces them in a copy of the tree with concrete values. A draw uses its own
/// stream, core::Rng(trial seed).stream("param:" + key path), so adding or removing a
/// parameter never changes the draws of the others. The resolved tree then goes to the
/// typed readers of the other layers like any hand-written YAML.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/config_reader.hpp"

namespace crawlbench::batch {

/// True when `node` is a map written as a distribution (it has one of the keys uniform,
/// normal, int, choice, grid).
bool is_distribution(const YAML::Node& node);

/// Walks a subtree read with the strict reader: checks every distribution in it (reported at
/// its file:line:col and key path) and accepts everything else as pass-through YAML for the
/// reader of another layer.
void check_distributions(const core::ConfigNode& node);

/// One sweep axis of a scenario: the key path of a {grid: [...]} and its values.
struct GridAxis {
  std::string key_path;            ///< e.g. "terrain.height_m"
  std::vector<YAML::Node> values;  ///< in the order written
};

/// The grid axes of a tree, in document order (maps in key order as written).
std::vector<GridAxis> find_grid_axes(const YAML::Node& tree);

/// Number of points of the Cartesian product of `axes` (1 when there are none).
size_t grid_point_count(const std::vector<GridAxis>& axes);

/// A value chosen for one parameter of one trial.
struct ParameterValue {
  std::string key_path;  ///< where in the trial document
  std::string kind;      ///< uniform, normal, int, choice, grid
  YAML::Node value;      ///< the concrete value written into the tree
};

/// A tree with every distribution replaced by a value, and the values chosen.
struct Resolution {
  YAML::Node tree;                         ///< a deep copy; the input is not changed
  std::vector<ParameterValue> parameters;  ///< in document order
};

/// Resolves `tree` for one trial: grids take their values at `grid_point` (mixed radix over
/// the axes of find_grid_axes, the last axis fastest), random distributions draw from
/// streams of `seed`. The tree must have passed check_distributions.
Resolution resolve_parameters(const YAML::Node& tree, size_t grid_point, uint64_t seed);

/// Shortest decimal text that reads back as exactly `x` ("0.2", not "0.20000000000000001").
std::string format_double(double x);

/// Emits a YAML tree as block-style text (what Trial::resolved_yaml holds).
std::string emit_yaml(const YAML::Node& tree);

/// A deep copy of a YAML tree (yaml-cpp nodes are references; assignment aliases).
YAML::Node deep_copy(const YAML::Node& node);

}  // namespace crawlbench::batch
