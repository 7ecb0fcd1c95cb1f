#pragma once
// "Did you mean ...?" for misspelt names: options, commands, styles, line types, views.
#include <span>
#include <string>
#include <string_view>

namespace lw {

// The candidate nearest to `word` by edit distance (insertions, deletions, substitutions and
// swaps of two neighbours), if it is near enough to be a likely typo: at most one edit for
// short words, about one in three for longer ones. Empty when none is.
std::string nearest_name(std::string_view word, std::span<const std::string_view> candidates);

// "; did you mean 'NAME'?" for nearest_name, or "" when there is none.
std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace lw
