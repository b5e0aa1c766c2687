#include "core/config_reader.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include "core/text.hpp"

namespace crawlbench::core {

std::string describe_found(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "'" + node.Scalar() + "'";
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// A number printed as the user would have written it.
std::string format_number(double x) {
  std::ostringstream out;
  out.precision(12);
  out << x;
  return out.str();
}

// Mapping lookup that never inserts (non-const YAML::Node::operator[] would).
std::optional<std::pair<YAML::Node, YAML::Node>> find_entry(const YAML::Node& map,
                                                            std::string_view key) {
  if (!map.IsMap()) return std::nullopt;
  for (const auto& entry : map) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) {
      return std::make_pair(entry.first, entry.second);
    }
  }
  return std::nullopt;
}

}  // namespace

// ---- Diagnostic, Diagnostics, ConfigError -------------------------------------------------

std::string Diagnostic::format() const {
  std::string out = where.file.empty() ? "<config>" : where.file;
  if (where.line > 0) {
    out += ":" + std::to_string(where.line);
    if (where.column > 0) out += ":" + std::to_string(where.column);
  }
  out += ": error: ";
  if (!key_path.empty()) out += key_path + ": ";
  out += message;
  return out;
}

void Diagnostics::add(Diagnostic diagnostic) {
  ++total_;
  if (kept_.size() < limit_) kept_.push_back(std::move(diagnostic));
}

std::string Diagnostics::format() const {
  // In file order, as an editor would show them; problems without a line first.
  std::vector<Diagnostic> sorted = kept_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.where.file, a.where.line, a.where.column) <
           std::tie(b.where.file, b.where.line, b.where.column);
  });
  std::string out;
  for (const Diagnostic& d : sorted) out += d.format() + "\n";
  if (total_ > kept_.size()) {
    out += "... and " + std::to_string(total_ - kept_.size()) + " more problems\n";
  }
  return out;
}

ConfigError::ConfigError(Diagnostics diagnostics)
    : InputError(diagnostics.format()), diagnostics_(std::move(diagnostics)) {}

// ---- Range --------------------------------------------------------------------------------

bool Range::contains(double x) const {
  if (min && (min_exclusive ? !(x > *min) : !(x >= *min))) return false;
  if (max && (max_exclusive ? !(x < *max) : !(x <= *max))) return false;
  return true;
}

std::string Range::describe() const {
  if (min && max) {
    return std::string("in ") + (min_exclusive ? "(" : "[") + format_number(*min) + ", " +
           format_number(*max) + (max_exclusive ? ")" : "]");
  }
  if (min) return (min_exclusive ? "> " : ">= ") + format_number(*min);
  if (max) return (max_exclusive ? "< " : "<= ") + format_number(*max);
  return "";
}

// ---- ConfigNode ---------------------------------------------------------------------------

ConfigNode::ConfigNode(YAML::Node node, std::string path, ConfigDocument* document)
    : node_(std::move(node)), path_(std::move(path)), document_(document) {}

ConfigNode ConfigNode::make_child(const YAML::Node& node, std::string path) const {
  return ConfigNode(node, std::move(path), document_);
}

std::string ConfigNode::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

SourceLocation ConfigNode::location() const {
  SourceLocation where;
  if (document_) where.file = document_->file_name();
  if (node_.IsDefined()) {
    const YAML::Mark mark = node_.Mark();
    if (!mark.is_null()) {
      where.line = mark.line + 1;
      where.column = mark.column + 1;
    }
  }
  return where;
}

std::filesystem::path ConfigNode::base_directory() const {
  return document_ ? document_->base_directory() : std::filesystem::current_path();
}

void ConfigNode::error(const std::string& message) const {
  if (!document_) throw InputError(path_ + ": " + message);
  document_->report(node_.IsDefined() ? node_.Mark() : YAML::Mark::null_mark(), path_, message);
}

void ConfigNode::error_at(std::string_view key, const std::string& message) const {
  ConfigNode at = child(key);
  if (at.exists()) {
    at.error(message);
  } else {
    document_->report(node_.IsDefined() ? node_.Mark() : YAML::Mark::null_mark(), child_path(key),
                      message);
  }
}

bool ConfigNode::has(std::string_view key) const {
  if (!node_.IsMap()) return false;
  document_->mark_known(node_, key);
  return find_entry(node_, key).has_value();
}

ConfigNode ConfigNode::child(std::string_view key) const {
  if (!exists()) return make_child(YAML::Node(YAML::NodeType::Undefined), child_path(key));
  if (!node_.IsMap()) {
    error("expected a map (key: value lines), found " + describe_found(node_));
    return make_child(YAML::Node(YAML::NodeType::Undefined), child_path(key));
  }
  document_->mark_known(node_, key);
  auto entry = find_entry(node_, key);
  if (!entry) return make_child(YAML::Node(YAML::NodeType::Undefined), child_path(key));
  return make_child(entry->second, child_path(key));
}

std::vector<ConfigNode> ConfigNode::elements() const {
  std::vector<ConfigNode> out;
  if (!exists()) return out;
  if (!node_.IsSequence()) {
    error("expected a list, found " + describe_found(node_));
    return out;
  }
  for (size_t i = 0; i < node_.size(); ++i) {
    out.push_back(make_child(node_[i], path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<std::pair<std::string, ConfigNode>> ConfigNode::entries() const {
  std::vector<std::pair<std::string, ConfigNode>> out;
  if (!exists()) return out;
  if (!node_.IsMap()) {
    error("expected a map (name: value lines), found " + describe_found(node_));
    return out;
  }
  for (const auto& entry : node_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    document_->mark_known(node_, key);
    out.emplace_back(key, make_child(entry.second, child_path(key)));
  }
  return out;
}

void ConfigNode::allow(std::string_view key) const {
  if (node_.IsMap()) document_->mark_known(node_, key);
}

void ConfigNode::accept_any() const {
  if (exists()) document_->mark_accept_all(node_);
}

bool ConfigNode::require(std::string_view key) const {
  if (!exists()) {
    error("missing; expected a map with the key '" + std::string(key) + "'");
    return false;
  }
  if (has(key)) return true;
  error("missing required key '" + std::string(key) + "'");
  return false;
}

std::optional<double> ConfigNode::as_double(const Range& range) const {
  const std::string expected =
      "a number" + (range.describe().empty() ? std::string() : " " + range.describe());
  if (!node_.IsScalar()) {
    error("expected " + expected + ", found " + describe_found(node_));
    return std::nullopt;
  }
  double x = 0.0;
  if (!YAML::convert<double>::decode(node_, x)) {
    error("expected " + expected + ", found " + describe_found(node_));
    return std::nullopt;
  }
  if (!std::isfinite(x)) {
    error("expected a finite number, found " + describe_found(node_));
    return std::nullopt;
  }
  if (!range.contains(x)) {
    error("expected " + expected + ", found " + format_number(x));
    return std::nullopt;
  }
  return x;
}

std::optional<int64_t> ConfigNode::as_int(const Range& range) const {
  const std::string expected =
      "an integer" + (range.describe().empty() ? std::string() : " " + range.describe());
  long long x = 0;
  if (!node_.IsScalar() || !YAML::convert<long long>::decode(node_, x)) {
    error("expected " + expected + ", found " + describe_found(node_));
    return std::nullopt;
  }
  if (!range.contains(static_cast<double>(x))) {
    error("expected " + expected + ", found " + std::to_string(x));
    return std::nullopt;
  }
  return static_cast<int64_t>(x);
}

std::optional<std::string> ConfigNode::as_string() const {
  if (!node_.IsScalar()) {
    error("expected a string, found " + describe_found(node_));
    return std::nullopt;
  }
  return node_.Scalar();
}

void ConfigNode::read(std::string_view key, double& value, const Range& range) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  if (auto x = c.as_double(range)) value = *x;
}

void ConfigNode::read(std::string_view key, int& value, const Range& range) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  const auto x = c.as_int(range);
  if (!x) return;
  // A value that fits the reader's int64 but not an int is refused, not wrapped.
  if (*x < std::numeric_limits<int>::min() || *x > std::numeric_limits<int>::max()) {
    c.error("expected an integer" +
            (range.describe().empty() ? std::string() : " " + range.describe()) +
            " that fits 32 bits, found " + std::to_string(*x));
    return;
  }
  value = static_cast<int>(*x);
}

void ConfigNode::read(std::string_view key, int64_t& value, const Range& range) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  if (auto x = c.as_int(range)) value = *x;
}

void ConfigNode::read(std::string_view key, uint64_t& value) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  unsigned long long x = 0;
  const bool negative =
      c.node_.IsScalar() && !c.node_.Scalar().empty() && c.node_.Scalar()[0] == '-';
  if (!c.node_.IsScalar() || negative || !YAML::convert<unsigned long long>::decode(c.node_, x)) {
    c.error("expected a non-negative integer, found " + describe_found(c.node_));
    return;
  }
  value = static_cast<uint64_t>(x);
}

void ConfigNode::read(std::string_view key, bool& value) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  bool x = false;
  if (!c.node_.IsScalar() || !YAML::convert<bool>::decode(c.node_, x)) {
    c.error("expected true or false, found " + describe_found(c.node_));
    return;
  }
  value = x;
}

void ConfigNode::read(std::string_view key, std::string& value) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  if (auto s = c.as_string()) value = *s;
}

void ConfigNode::read(std::string_view key, std::vector<double>& value, const Range& range,
                      std::optional<size_t> size) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  if (!c.is_sequence()) {
    c.error("expected a list of numbers, found " + describe_found(c.node_));
    return;
  }
  if (size && c.node_.size() != *size) {
    c.error("expected a list of " + std::to_string(*size) + " numbers, found " +
            std::to_string(c.node_.size()));
    return;
  }
  std::vector<double> out;
  bool ok = true;
  for (const ConfigNode& element : c.elements()) {
    auto x = element.as_double(range);
    ok = ok && x.has_value();
    out.push_back(x.value_or(0.0));
  }
  if (ok) value = std::move(out);
}

void ConfigNode::read(std::string_view key, std::vector<std::string>& value) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  if (!c.is_sequence()) {
    c.error("expected a list of strings, found " + describe_found(c.node_));
    return;
  }
  std::vector<std::string> out;
  bool ok = true;
  for (const ConfigNode& element : c.elements()) {
    auto s = element.as_string();
    ok = ok && s.has_value();
    out.push_back(s.value_or(""));
  }
  if (ok) value = std::move(out);
}

void ConfigNode::read_choice(std::string_view key, std::string& value,
                             std::span<const std::string> choices) const {
  ConfigNode c = child(key);
  if (!c.exists()) return;
  auto s = c.as_string();
  if (!s) return;
  for (const std::string& choice : choices) {
    if (*s == choice) {
      value = *s;
      return;
    }
  }
  std::string message = "expected one of " + join_or(choices) + ", found '" + *s + "'";
  if (auto suggestion = closest_match(*s, choices)) {
    message += " (did you mean '" + *suggestion + "'?)";
  }
  c.error(message);
}

void ConfigNode::read_degrees(std::string_view key, double& value_rad,
                              const Range& range_deg) const {
  double degrees = value_rad * 180.0 / kPi;
  ConfigNode c = child(key);
  if (!c.exists()) return;
  if (auto x = c.as_double(range_deg)) {
    degrees = *x;
    value_rad = degrees * kPi / 180.0;
  }
}

}  // namespace crawlbench::core
