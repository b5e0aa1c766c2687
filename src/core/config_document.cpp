// ConfigDocument: loading a YAML text (refusing binary files and aliases that expand beyond
// any config's size), the marks of every key for file:line:column messages, and the check that
// every key was read. ConfigNode's typed reads are in config_reader.cpp.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "core/config_reader.hpp"
#include "core/text.hpp"

namespace crawlbench::core {
namespace {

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
