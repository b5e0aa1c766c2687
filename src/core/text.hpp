#pragma once
/// Small text helpers shared by the config reader and the command line.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace crawlbench::core {

/// Levenshtein distance between two strings (insertions, deletions, substitutions cost 1).
int edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word`, if it is close enough to be a plausible misspelling.
std::optional<std::string> closest_match(std::string_view word,
                                         std::span<const std::string> candidates);

/// "a, b or c" — a human list.
std::string join_or(std::span<const std::string> words);

/// Joins with a separator.
std::string join(std::span<const std::string> words, std::string_view separator);

}  // namespace crawlbench::core
