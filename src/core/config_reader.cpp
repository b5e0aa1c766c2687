#include "core/config_reader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "core/text.hpp"

namespace crawlbench::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A number printed as the user would have written it.
std::string format_number(double x) {
  std::ostringstream out;
  out.precision(12);
  out << x;
  return out.str();
}

// "a string 'abc'", "a list", "a map", "nothing": what a node holds, for error messages.
std::string describe_found(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "'" + node.Scalar() + "'";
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

bool looks_binary(std::string_view text) {
  if (text.find('\0') != std::string_view::npos) return true;
  // Count control characters other than tab, newline and carriage return.
  size_t control = 0;
  for (unsigned char c : text) {
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') ++control;
  }
  return control > 0;
}

// Replaces the characters of a line (0-based) with spaces; false if there is nothing to blank.
bool blank_line(std::string& text, int line) {
  size_t begin = 0;
  for (int l = 0; l < line; ++l) {
    begin = text.find('\n', begin);
    if (begin == std::string::npos) return false;
    ++begin;
  }
  const size_t end = std::min(text.find('\n', begin), text.size());
  bool changed = false;
  for (size_t i = begin; i < end; ++i) {
    if (text[i] != ' ') changed = true;
    text[i] = ' ';
  }
  return changed;
}

/// The most values a config file may stand for with its aliases expanded. The largest config
/// of the repository holds a few thousand; a suite's trials come from distributions and grids,
/// not from written-out values.
constexpr uint64_t kMaxExpandedNodes = 1'000'000;

/// Counts the nodes of a YAML text as its readers see them, every alias expanded, from the
/// parser's events alone (linear in the text). An alias stands for a whole copy of its anchored
/// node to everything that walks the tree, so nine lines of nested aliases (the "billion
/// laughs") stand for 10^9 nodes: walked, merged or emitted, they exhaust memory and time.
class ExpandedNodeCount : public YAML::EventHandler {
 public:
  explicit ExpandedNodeCount(uint64_t limit) : limit_(limit) {}
  bool over() const { return over_; }
  const YAML::Mark& where() const { return where_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchored_.find(anchor);
    add(mark, it == anchored_.end() ? 1 : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open_.push_back({1, anchor, mark});
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open_.push_back({1, anchor, mark});
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    uint64_t nodes;
    YAML::anchor_t anchor;
    YAML::Mark mark;
  };
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) anchored_[anchor] = 1;
    add(mark, 1);
  }
  void close() {
    const Open done = open_.back();
    open_.pop_back();
    if (done.anchor != YAML::NullAnchor) anchored_[done.anchor] = done.nodes;
    add(done.mark, done.nodes);
  }
  // Saturates at limit + 1, so the sums cannot overflow however deep the nesting.
  void add(const YAML::Mark& mark, uint64_t nodes) {
    uint64_t& into = open_.empty() ? total_ : open_.back().nodes;
    into = std::min(limit_ + 1, into + std::min(nodes, limit_ + 1));
    if (into > limit_ && !over_) {
      over_ = true;
      where_ = mark;
    }
  }
  uint64_t limit_, total_ = 0;
  std::vector<Open> open_;
  std::unordered_map<YAML::anchor_t, uint64_t> anchored_;
  bool over_ = false;
  YAML::Mark where_ = YAML::Mark::null_mark();
};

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

// ---- ConfigDocument -----------------------------------------------------------------------

ConfigDocument::ConfigDocument(std::string file_name, std::filesystem::path base_directory,
                               std::shared_ptr<Diagnostics> sink)
    : file_name_(std::move(file_name)),
      base_directory_(std::move(base_directory)),
      diagnostics_(sink ? std::move(sink) : std::make_shared<Diagnostics>()) {}

std::unique_ptr<ConfigDocument> ConfigDocument::load_file(const std::filesystem::path& file,
                                                          std::shared_ptr<Diagnostics> sink) {
  std::unique_ptr<ConfigDocument> document(
      new ConfigDocument(file.string(), file.parent_path(), std::move(sink)));
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    document->report(YAML::Mark::null_mark(), "", "cannot read the file: it does not exist");
    return document;
  }
  if (std::filesystem::is_directory(file, ec)) {
    document->report(YAML::Mark::null_mark(), "", "cannot read the file: it is a directory");
    return document;
  }
  // A device or a pipe (an include of /dev/zero, /dev/stdin) would be read forever.
  if (!std::filesystem::is_regular_file(file, ec)) {
    document->report(YAML::Mark::null_mark(), "", "cannot read the file: it is not a regular file");
    return document;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    document->report(YAML::Mark::null_mark(), "", "cannot open the file for reading");
    return document;
  }
  std::ostringstream text;
  text << in.rdbuf();
  document->parse(text.str());
  return document;
}

std::unique_ptr<ConfigDocument> ConfigDocument::load_string(std::string_view text, std::string name,
                                                            std::shared_ptr<Diagnostics> sink) {
  std::unique_ptr<ConfigDocument> document(
      new ConfigDocument(std::move(name), std::filesystem::current_path(), std::move(sink)));
  document->parse(std::string(text));
  return document;
}

void ConfigDocument::parse(std::string text) {
  if (looks_binary(text)) {
    report(YAML::Mark::null_mark(), "", "not a YAML text file (it contains binary data)");
    return;
  }
  // On a syntax error, report it, blank the offending line and parse again, so that one
  // typo does not hide the other problems of the file. Line numbers stay as they were. The
  // parser often notices a problem a line or two after its cause (an unclosed bracket), so the
  // line to blank is the one among the last three whose removal lets parsing get furthest.
  constexpr int kMaxSyntaxErrors = 10;
  if (text.find('*') != std::string::npos) {
    ExpandedNodeCount count(kMaxExpandedNodes);
    try {
      std::istringstream stream(text);
      YAML::Parser parser(stream);
      while (!count.over() && parser.HandleNextDocument(count)) {
      }
    } catch (const YAML::Exception&) {
      // A syntax error: reported, with recovery, by the parse below.
    }
    if (count.over()) {
      report(count.where(), "",
             "YAML aliases expand this file to more than " + std::to_string(kMaxExpandedNodes) +
                 " values (nested aliases multiply: '*name' stands for a whole copy of what "
                 "'&name' marks); write the values out, or alias less");
      return;
    }
  }
  for (int attempt = 0;; ++attempt) {
    try {
      root_ = YAML::Load(text);
      break;
    } catch (const YAML::ParserException& e) {
      std::optional<int> best_line;
      int best_position = e.mark.pos;
      for (int line = e.mark.line; line >= std::max(0, e.mark.line - 2); --line) {
        std::string candidate = text;
        if (!blank_line(candidate, line)) continue;
        try {
          (void)YAML::Load(candidate);
          best_line = line;
          break;
        } catch (const YAML::ParserException& later) {
          if (later.mark.pos > best_position) {
            best_line = line;
            best_position = later.mark.pos;
          }
        }
      }
      std::string message = "YAML syntax error: " + e.msg;
      if (best_line && *best_line != e.mark.line) {
        message += " (the problem starts on line " + std::to_string(*best_line + 1) + ")";
      }
      report(e.mark, "", message);
      if (!best_line || attempt + 1 >= kMaxSyntaxErrors) return;  // nothing more to recover
      blank_line(text, *best_line);
    }
  }
  if (!root_.IsDefined() || root_.IsNull()) {
    report(YAML::Mark::null_mark(), "", "the file is empty; expected a map of settings");
    return;
  }
  if (!root_.IsMap()) {
    report(root_.Mark(), "",
           "expected a map of settings (key: value lines), found " + describe_found(root_));
    return;
  }
  parsed_ = true;
}

void ConfigDocument::report(const YAML::Mark& mark, const std::string& path,
                            const std::string& message) {
  Diagnostic d;
  d.where.file = file_name_;
  if (!mark.is_null()) {
    d.where.line = mark.line + 1;
    d.where.column = mark.column + 1;
  }
  d.key_path = path;
  d.message = message;
  if (key_origins_) {
    if (const std::optional<KeyOrigin> origin = key_origins_(path)) {
      d.where = origin->where;
      d.message += " (in " + file_name_ + (origin->note.empty() ? "" : "; " + origin->note) + ")";
    }
  }
  diagnostics_->add(std::move(d));
}

ConfigDocument::MarkKey ConfigDocument::key_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return {mark.line, mark.column};
}

void ConfigDocument::mark_known(const YAML::Node& map, std::string_view key) {
  known_keys_[key_of(map)].insert(std::string(key));
}

void ConfigDocument::mark_accept_all(const YAML::Node& node) { accept_all_.insert(key_of(node)); }

void ConfigDocument::check_unknown_keys() {
  if (parsed_) walk_unknown(root_, "");
}

void ConfigDocument::walk_unknown(const YAML::Node& node, const std::string& path) {
  if (accept_all_.count(key_of(node))) return;
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      walk_unknown(node[i], path + "[" + std::to_string(i) + "]");
    }
    return;
  }
  if (!node.IsMap()) return;
  auto known = known_keys_.find(key_of(node));
  if (known == known_keys_.end()) return;  // never read: its parent reported it, or it is opaque
  std::vector<std::string> candidates(known->second.begin(), known->second.end());
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    const std::string key_path = path.empty() ? key : path + "." + key;
    if (known->second.count(key)) {
      walk_unknown(entry.second, key_path);
      continue;
    }
    std::string message = "unknown key '" + key + "'";
    if (auto suggestion = closest_match(key, candidates)) {
      message += " (did you mean '" + *suggestion + "'?)";
    } else if (!candidates.empty()) {
      message += "; expected one of: " + join(candidates, ", ");
    }
    report(entry.first.Mark(), key_path, message);
  }
}

void ConfigDocument::finish() {
  check_unknown_keys();
  if (!diagnostics_->empty()) throw ConfigError(*diagnostics_);
}

}  // namespace crawlbench::core
