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

/// Text made safe inside XML or HTML elements and attributes: & < > " ' become entities and
/// control characters other than tab and newlines (not allowed in XML 1.0) are dropped.
std::string escape_xml(std::string_view text);

/// The current UTC time formatted with strftime's `format` (default ISO 8601, "...T...Z").
std::string utc_timestamp(const char* format = "%Y-%m-%dT%H:%M:%SZ");

/// Joins with a separator.
std::string join(std::span<const std::string> words, std::string_view separator);

}  // namespace crawlbench::core
