#include "batch/distributions.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/rng.hpp"

namespace crawlbench::batch {
namespace {

constexpr std::array<const char*, 5> kKinds = {"uniform", "normal", "int", "choice", "grid"};

std::string kind_of(const YAML::Node& node) {
  for (const char* kind : kKinds) {
    if (node[kind]) return kind;
  }
  return {};
}

std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// Reads [a, b] with a <= b from a distribution's key.
bool read_pair(const core::ConfigNode& node, std::string_view key, bool integer, double& a,
               double& b) {
  const core::ConfigNode list = node.child(key);
  if (!list.is_sequence() || list.yaml().size() != 2) {
    list.error("expected a list of two numbers [a, b]");
    return false;
  }
  const auto items = list.elements();
  std::optional<double> x, y;
  if (integer) {
    auto i = items[0].as_int(), j = items[1].as_int();
    if (i) x = static_cast<double>(*i);
    if (j) y = static_cast<double>(*j);
  } else {
    x = items[0].as_double();
    y = items[1].as_double();
  }
  if (!x || !y) return false;
  a = *x;
  b = *y;
  return true;
}

void check_one(const core::ConfigNode& node) {
  const std::string kind = kind_of(node.yaml());
  int kinds = 0;
  for (const char* k : kKinds) kinds += node.yaml()[k] ? 1 : 0;
  if (kinds > 1) {
    node.error(
        "a parameter takes one distribution; found several of uniform, normal, int, "
        "choice, grid");
  }
  double a = 0.0, b = 0.0;
  if (kind == "uniform") {
    if (read_pair(node, "uniform", false, a, b) && !(a <= b)) {
      node.error_at("uniform", "expected [a, b] with a <= b");
    }
  } else if (kind == "normal") {
    if (read_pair(node, "normal", false, a, b) && !(b >= 0.0)) {
      node.error_at("normal", "expected [mu, sigma] with sigma >= 0");
    }
    if (node.has("clip")) {
      if (read_pair(node, "clip", false, a, b) && !(a <= b)) {
        node.error_at("clip", "expected [a, b] with a <= b");
      }
    }
  } else if (kind == "int") {
    if (read_pair(node, "int", true, a, b) && !(a <= b)) {
      node.error_at("int", "expected [a, b] with a <= b");
    }
  } else {  // choice, grid
    const core::ConfigNode list = node.child(kind);
    if (!list.is_sequence() || list.yaml().size() == 0) {
      list.error("expected a non-empty list of values");
      return;
    }
    for (const core::ConfigNode& item : list.elements()) {
      if (is_distribution(item.yaml())) item.error("a " + kind + " value cannot be a distribution");
      item.accept_any();
    }
  }
}

void collect_axes(const YAML::Node& node, const std::string& path, std::vector<GridAxis>& axes) {
  if (is_distribution(node)) {
    if (node["grid"]) {
      GridAxis axis{path, {}};
      for (const auto& v : node["grid"]) axis.values.push_back(v);
      axes.push_back(std::move(axis));
    }
    return;
  }
  if (node.IsMap()) {
    for (const auto& entry : node) {
      collect_axes(entry.second, child_path(path, entry.first.Scalar()), axes);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      collect_axes(node[i], path + "[" + std::to_string(i) + "]", axes);
    }
  }
}

double pair_at(const YAML::Node& node, size_t i) { return node[i].as<double>(); }

struct Resolver {
  uint64_t seed;
  std::vector<size_t> grid_digits;  // value index per axis, in axis order
  size_t next_axis = 0;
  std::vector<ParameterValue> parameters;

  YAML::Node draw(const YAML::Node& node, const std::string& path) {
    const std::string kind = kind_of(node);
    core::Rng rng = core::Rng(seed).stream("param:" + path);
    YAML::Node value;
    if (kind == "uniform") {
      value = YAML::Node(
          format_double(rng.uniform(pair_at(node["uniform"], 0), pair_at(node["uniform"], 1))));
    } else if (kind == "normal") {
      double x = rng.normal(pair_at(node["normal"], 0), pair_at(node["normal"], 1));
      if (node["clip"]) x = std::clamp(x, pair_at(node["clip"], 0), pair_at(node["clip"], 1));
      value = YAML::Node(format_double(x));
    } else if (kind == "int") {
      const auto a = node["int"][0].as<int64_t>(), b = node["int"][1].as<int64_t>();
      value = YAML::Node(std::to_string(rng.uniform_int(a, b)));
    } else if (kind == "choice") {
      const auto i = rng.uniform_int(0, static_cast<int64_t>(node["choice"].size()) - 1);
      value = deep_copy(node["choice"][static_cast<size_t>(i)]);
    } else {  // grid
      if (next_axis >= grid_digits.size()) throw std::logic_error("grid axes out of step");
      value = deep_copy(node["grid"][grid_digits[next_axis++]]);
    }
    parameters.push_back({path, kind, value});
    return value;
  }

  YAML::Node copy(const YAML::Node& node, const std::string& path) {
    if (is_distribution(node)) return draw(node, path);
    if (node.IsMap()) {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& entry : node) {
        out[entry.first.Scalar()] = copy(entry.second, child_path(path, entry.first.Scalar()));
      }
      return out;
    }
    if (node.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (size_t i = 0; i < node.size(); ++i) {
        out.push_back(copy(node[i], path + "[" + std::to_string(i) + "]"));
      }
      return out;
    }
    return deep_copy(node);
  }
};

}  // namespace

bool is_distribution(const YAML::Node& node) {
  if (!node.IsMap()) return false;
  return !kind_of(node).empty();
}

void check_distributions(const core::ConfigNode& node) {
  if (!node.exists()) return;
  if (is_distribution(node.yaml())) {
    check_one(node);
    return;
  }
  if (node.is_map()) {
    for (const auto& [key, child] : node.entries()) check_distributions(child);
    return;
  }
  if (node.is_sequence()) {
    for (const auto& child : node.elements()) check_distributions(child);
  }
}

std::vector<GridAxis> find_grid_axes(const YAML::Node& tree) {
  std::vector<GridAxis> axes;
  collect_axes(tree, "", axes);
  return axes;
}

size_t grid_point_count(const std::vector<GridAxis>& axes) {
  // Saturates: a grid with more points than size_t holds is refused by the run's trial limit.
  size_t n = 1;
  for (const auto& axis : axes) {
    const size_t values = axis.values.size();
    if (values != 0 && n > std::numeric_limits<size_t>::max() / values) {
      return std::numeric_limits<size_t>::max();
    }
    n *= values;
  }
  return n;
}

Resolution resolve_parameters(const YAML::Node& tree, size_t grid_point, uint64_t seed) {
  const auto axes = find_grid_axes(tree);
  Resolver resolver{seed, std::vector<size_t>(axes.size(), 0), 0, {}};
  size_t rest = grid_point % grid_point_count(axes);
  for (size_t i = axes.size(); i-- > 0;) {
    resolver.grid_digits[i] = rest % axes[i].values.size();
    rest /= axes[i].values.size();
  }
  Resolution out;
  out.tree = resolver.copy(tree, "");
  out.parameters = std::move(resolver.parameters);
  return out;
}

std::string format_double(double x) {
  if (!std::isfinite(x)) return x != x ? ".nan" : (x > 0 ? ".inf" : "-.inf");
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  std::string text(buffer.data(), result.ptr);
  // "1e-05" and "2" are valid YAML numbers already; keep integers recognisable as floats.
  return text;
}

std::string emit_yaml(const YAML::Node& tree) {
  YAML::Emitter emitter;
  emitter.SetIndent(2);
  emitter << tree;
  return std::string(emitter.c_str()) + "\n";
}

YAML::Node deep_copy(const YAML::Node& node) { return YAML::Clone(node); }

}  // namespace crawlbench::batch
