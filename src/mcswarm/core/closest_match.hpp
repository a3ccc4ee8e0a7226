// "Did you mean ...?" for a mistyped name: the closest of a list of valid names.
//
// Used for config keys, choice values (policies, models, protocols) and subcommands. Closeness is
// the optimal-string-alignment distance (insertions, deletions, substitutions and swaps of two
// neighbouring characters each cost 1), compared case-insensitively; a name counts as a near miss
// when at most a third of its letters (at least 1, at most 3) are off, so `durration_s` finds
// `duration_s` and `mxied` finds `mixed`, but `frobnicate` finds nothing.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mcswarm {

/// The optimal-string-alignment edit distance between `a` and `b`, ignoring ASCII case.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `word` if it is a near miss (see above); ties go to the earlier one.
[[nodiscard]] std::optional<std::string_view> closest_match(std::string_view word,
                                                            std::span<const std::string_view> candidates);

/// " (did you mean 'x'?)" for the closest near miss, or "" if there is none.
[[nodiscard]] std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace mcswarm
