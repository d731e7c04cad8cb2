#pragma once
// "did you mean": the known word closest to a misspelt one (keys, datarefs, block names).
#include <string>
#include <string_view>
#include <vector>

namespace pb {

// Levenshtein distance (insert, delete, substitute: 1 each).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate with the smallest edit distance to `word`, if it is close enough to be a
// plausible typo (distance <= max(2, |word|/3)); empty otherwise. The first of equals wins.
std::string closest(std::string_view word, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" or "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace pb
