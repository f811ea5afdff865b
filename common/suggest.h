#pragma once
// "Did you mean ...?" for command lines: the candidate closest to a misspelt
// word by edit distance (insertions, deletions, substitutions and swaps of two
// neighbouring characters each count one), when it is close enough to be a
// typo: at most 1 edit for words up to 4 characters, else at most 1/3 of the
// word's length (so "--rates" finds "--rate", "stauts" finds "status").

#include <string>
#include <vector>

namespace rheo {

std::size_t edit_distance(const std::string& a, const std::string& b);

// The closest candidate, or "" when none is close enough (ties: the first).
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace rheo
