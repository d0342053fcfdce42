#pragma once
// Spelling suggestions for unknown keys and names ("raduis" -> "radius").
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace deflect {

// Optimal-string-alignment distance: insertions, deletions, substitutions and
// swaps of two neighbours each cost 1 (a swap is the commonest typo). ASCII
// letters compare case-insensitively.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The nearest candidate, if it is close enough to be a plausible typo:
// distance <= max(2, |word| / 3), and fewer edits than either word's length
// (so "x" does not "suggest" every one-letter key). Ties go to the earlier
// candidate, so callers control preference by order.
std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates);

}  // namespace deflect
