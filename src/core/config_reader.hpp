#pragma once
/// Strict YAML config reading shared by every config type (suites, terrains, robot, controllers).
///
/// Each config type is a plain struct whose member initialisers are its defaults, plus one
/// reader function `FooConfig read_foo(const ConfigNode&)`. The reader asks for each key with
/// its expectation; every problem — syntax, unknown key, wrong type, out of range — is collected
/// with file:line:column and key path, and all of them are reported at the end, not only the
/// first. Unknown keys get a "did you mean" suggestion from the keys the reader asked for.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace crawlbench::core {

/// What a YAML node holds, for error messages: "a list", "a map", "nothing" or the scalar in
/// quotes ("'abc'").
std::string describe_found(const YAML::Node& node);

/// Where in a file a problem is. Lines and columns count from 1; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// One problem found in a config.
struct Diagnostic {
  SourceLocation where;
  std::string key_path;  ///< e.g. "scenarios[2].terrain.height_m"; empty for the whole file
  std::string message;   ///< what was expected and what was found

  /// "file:line:column: error: key.path: message"
  std::string format() const;
};

/// Every problem found while reading configs, in the order found, up to a limit.
class Diagnostics {
 public:
  explicit Diagnostics(size_t limit = 50) : limit_(limit) {}
  void add(Diagnostic diagnostic);
  bool empty() const { return total_ == 0; }
  size_t total() const { return total_; }
  const std::vector<Diagnostic>& kept() const { return kept_; }
  /// One line per problem, and "... and N more" past the limit.
  std::string format() const;

 private:
  size_t limit_;
  size_t total_ = 0;
  std::vector<Diagnostic> kept_;
};

/// A config with problems; carries all of them. Exit code 2.
class ConfigError : public InputError {
 public:
  explicit ConfigError(Diagnostics diagnostics);
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

/// An expectation on a number: optional bounds, each inclusive or exclusive.
struct Range {
  std::optional<double> min;
  std::optional<double> max;
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::nullopt, true, false}; }
  static Range non_negative() { return {0.0, std::nullopt, false, false}; }
  static Range at_least(double a) { return {a, std::nullopt, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  /// (a, b]: useful for rates and fractions that must not be zero.
  static Range left_open(double a, double b) { return {a, b, true, false}; }

  bool contains(double x) const;
  /// "> 0", "in [0, 1]", "" when unbounded.
  std::string describe() const;
};

/// Where the user wrote a key of a generated document (a suite's trial, made from the suite,
/// its includes and terrain files), and how its value got there.
struct KeyOrigin {
  SourceLocation where;
  std::string note;  ///< e.g. "drawn from the distribution written here"; may be empty
};
/// The origin of a key path of a generated document; nullopt when none is known.
using KeyOrigins = std::function<std::optional<KeyOrigin>(const std::string& key_path)>;

class ConfigDocument;

/// A view of one node of a config document, with its key path. Cheap to copy.
/// Reading functions report problems to the document and leave the value at its default, so a
/// reader can go on and find every problem in one pass.
class ConfigNode {
 public:
  ConfigNode() = default;

  const std::string& path() const { return path_; }
  SourceLocation location() const;
  bool exists() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  /// The raw node, for readers with their own logic. Prefer the typed accessors.
  const YAML::Node& yaml() const { return node_; }
  /// The folder of the file this node came from, to resolve relative paths.
  std::filesystem::path base_directory() const;

  /// True when this node is a map holding `key`. Marks `key` as known.
  bool has(std::string_view key) const;
  /// The child at `key` of a map node (absent: a node for which exists() is false).
  /// Marks `key` as known; reports an error if this node exists and is not a map.
  ConfigNode child(std::string_view key) const;
  /// The elements of a sequence node; reports an error if it is not a sequence.
  std::vector<ConfigNode> elements() const;
  /// The entries of a map whose keys are names chosen by the user (e.g. a terrain library).
  std::vector<std::pair<std::string, ConfigNode>> entries() const;

  /// Declares that the key may appear without being read here (it is read elsewhere).
  void allow(std::string_view key) const;
  /// Accepts this whole subtree without checks (e.g. parameters passed to a plugin).
  void accept_any() const;

  // Optional fields: leave `value` untouched when the key is absent.
  void read(std::string_view key, double& value, const Range& range = {}) const;
  void read(std::string_view key, int& value, const Range& range = {}) const;
  void read(std::string_view key, int64_t& value, const Range& range = {}) const;
  void read(std::string_view key, uint64_t& value) const;
  void read(std::string_view key, bool& value) const;
  void read(std::string_view key, std::string& value) const;
  /// A list of numbers, each within `range`; `size` (if given) is the required length.
  void read(std::string_view key, std::vector<double>& value, const Range& range = {},
            std::optional<size_t> size = std::nullopt) const;
  void read(std::string_view key, std::vector<std::string>& value) const;
  /// A string from a fixed set; the error lists the choices and suggests the closest.
  void read_choice(std::string_view key, std::string& value,
                   std::span<const std::string> choices) const;
  /// An angle given in degrees (key ends in _deg) stored in radians.
  void read_degrees(std::string_view key, double& value_rad, const Range& range_deg = {}) const;

  /// Reports a missing key when `key` is absent. Returns whether it is present.
  bool require(std::string_view key) const;

  // Conversions of this node itself (e.g. a sequence element).
  std::optional<double> as_double(const Range& range = {}) const;
  std::optional<int64_t> as_int(const Range& range = {}) const;
  std::optional<std::string> as_string() const;

  /// Reports a problem at this node.
  void error(const std::string& message) const;
  /// Reports a problem at this node's `key` (or at this node if the key is absent).
  void error_at(std::string_view key, const std::string& message) const;

 private:
  friend class ConfigDocument;
  ConfigNode(YAML::Node node, std::string path, ConfigDocument* document);
  ConfigNode make_child(const YAML::Node& node, std::string path) const;
  std::string child_path(std::string_view key) const;

  YAML::Node node_;
  std::string path_;
  ConfigDocument* document_ = nullptr;
};

/// One parsed YAML file (or string) and the problems found in it. Keeps every node alive
/// while readers look at it. After reading, finish() reports the keys that no reader asked
/// for and throws ConfigError if any problem was found.
class ConfigDocument {
 public:
  /// Reads a file. A missing, unreadable, empty or binary file is reported as a problem
  /// (root() is then absent). Syntax errors are reported and, where the rest of the file can
  /// still be parsed without the offending lines, the rest is read too.
  static std::unique_ptr<ConfigDocument> load_file(const std::filesystem::path& file,
                                                   std::shared_ptr<Diagnostics> sink = nullptr);
  /// Reads text; `name` stands for the file name in messages.
  static std::unique_ptr<ConfigDocument> load_string(std::string_view text, std::string name,
                                                     std::shared_ptr<Diagnostics> sink = nullptr);

  ConfigNode root() { return ConfigNode(root_, "", this); }
  bool parsed() const { return parsed_; }
  const std::string& file_name() const { return file_name_; }
  const std::filesystem::path& base_directory() const { return base_directory_; }
  Diagnostics& diagnostics() { return *diagnostics_; }
  std::shared_ptr<Diagnostics> shared_diagnostics() { return diagnostics_; }

  /// Reports unknown keys, then throws ConfigError if there were any problems.
  void finish();
  /// Reports unknown keys; does not throw.
  void check_unknown_keys();

  void report(const YAML::Mark& mark, const std::string& path, const std::string& message);
  /// For a generated document: problems are reported where the user wrote the key (file,
  /// line), with the document's name and the origin's note after the message.
  void set_key_origins(KeyOrigins origins) { key_origins_ = std::move(origins); }

 private:
  friend class ConfigNode;
  ConfigDocument(std::string file_name, std::filesystem::path base_directory,
                 std::shared_ptr<Diagnostics> sink);
  void parse(std::string text);
  void mark_known(const YAML::Node& map, std::string_view key);
  void mark_accept_all(const YAML::Node& node);
  void walk_unknown(const YAML::Node& node, const std::string& path);

  using MarkKey = std::pair<int, int>;  // (line, column) of a node: unique within one file
  static MarkKey key_of(const YAML::Node& node);

  std::string file_name_;
  std::filesystem::path base_directory_;
  std::shared_ptr<Diagnostics> diagnostics_;
  YAML::Node root_;
  bool parsed_ = false;
  std::map<MarkKey, std::set<std::string, std::less<>>> known_keys_;  // per visited map
  std::set<MarkKey> accept_all_;
  KeyOrigins key_origins_;
};

/// Loads a file, runs `reader` on its root, reports unknown keys and throws ConfigError with
/// every problem found. The usual entry point for a config type.
template <typename Reader>
auto read_config_file(const std::filesystem::path& file, Reader&& reader) {
  auto document = ConfigDocument::load_file(file);
  using Result = decltype(reader(document->root()));
  if (!document->parsed()) {
    document->finish();
  }
  Result result = reader(document->root());
  document->finish();
  return result;
}

/// As read_config_file, for text held in memory (tests, inline specs).
template <typename Reader>
auto read_config_string(std::string_view text, std::string name, Reader&& reader) {
  auto document = ConfigDocument::load_string(text, std::move(name));
  using Result = decltype(reader(document->root()));
  if (!document->parsed()) {
    document->finish();
  }
  Result result = reader(document->root());
  document->finish();
  return result;
}

}  // namespace crawlbench::core
